"""Forward/inverse kinematics of the extension against PyKDL and Kinova's own DH model."""
import math

import numpy as np
import pytest

from jaco_teach.kinova.model import ArmModel, load_urdf_spec
from reference_kernels import PyKdlArm, kinova_dh_fk, random_configs


@pytest.fixture(scope="module")
def model():
    return ArmModel()


@pytest.fixture(scope="module")
def pykdl_arm():
    return PyKdlArm(load_urdf_spec())


def test_urdf_spec_matches_reference_table():
    spec = load_urdf_spec()
    mov = spec.movable
    assert [s.joint for s in mov] == [f"j2n6s300_joint_{i}" for i in range(1, 7)]
    assert [s.limited for s in mov] == [False, True, True, False, False, False]
    assert math.degrees(mov[1].lower) == pytest.approx(47) and math.degrees(mov[1].upper) == pytest.approx(313)
    assert math.degrees(mov[2].lower) == pytest.approx(19) and math.degrees(mov[2].upper) == pytest.approx(341)
    assert [round(math.degrees(s.velocity)) for s in mov] == [36, 36, 36, 48, 48, 48]
    assert [s.effort for s in mov] == [40, 80, 40, 20, 20, 20]
    assert [s.mass for s in mov] == [0.7477, 0.99, 0.6763, 0.426367, 0.426367, 0.99]
    assert spec.segments[-1].link == "j2n6s300_end_effector" and not spec.segments[-1].movable


def test_candle_pose_is_straight_up(model):
    T = model.fk(np.radians([180, 180, 180, 180, 0, 90]))
    assert T[2, 3] == pytest.approx(1.18, abs=0.005)
    assert np.hypot(T[0, 3], T[1, 3]) < 0.1


def test_fk_matches_pykdl_at_random_configurations(model, pykdl_arm):
    Q = random_configs(model, 200, seed=1)
    for q in Q:
        np.testing.assert_allclose(model.fk(q), pykdl_arm.fk(q), atol=1e-12)


def test_fk_matches_kinova_dh_model(model):
    # Kinova's DH model agrees with the URDF to 0.08 mm in position; its tool frame differs from the
    # URDF's by a constant rotation, which must then be the same at every configuration.
    Q = random_configs(model, 200, seed=2)
    rel = []
    for q in Q:
        T_urdf, T_dh = model.fk(q), kinova_dh_fk(q)
        assert np.linalg.norm(T_urdf[:3, 3] - T_dh[:3, 3]) < 1e-4
        rel.append(T_dh[:3, :3].T @ T_urdf[:3, :3])
    rel = np.array(rel)
    np.testing.assert_allclose(rel, np.broadcast_to(rel[0], rel.shape), atol=1e-3)


def test_fast_fk_and_jacobian_match_kdl_solvers(model):
    for q in random_configs(model, 100, seed=3):
        np.testing.assert_allclose(model.fk(q), model.ext.fk_kdl(q), atol=1e-12)
        np.testing.assert_allclose(model.jacobian(q), model.ext.jacobian_kdl(q), atol=1e-12)


def test_jacobian_matches_finite_differences(model):
    q = random_configs(model, 1, seed=4)[0]
    J = model.jacobian(q)
    h = 1e-6
    T0 = model.fk(q)
    for i in range(6):
        dq = np.zeros(6)
        dq[i] = h
        T1 = model.fk(q + dq)
        np.testing.assert_allclose((T1[:3, 3] - T0[:3, 3]) / h, J[:3, i], atol=1e-5)
        dR = (T1[:3, :3] - T0[:3, :3]) / h @ T0[:3, :3].T  # skew(w)
        np.testing.assert_allclose([dR[2, 1], dR[0, 2], dR[1, 0]], J[3:, i], atol=1e-5)


def test_batch_fk_and_point_batch_agree_with_single_fk(model):
    Q = random_configs(model, 50, seed=5)
    pos, rot = model.fk_batch(Q)
    assert pos.shape == (50, 3) and rot.shape == (50, 3, 3)
    p = np.array([0.01, -0.02, 0.3])
    pts = model.point_batch(Q, p)
    for i, q in enumerate(Q):
        T = model.fk(q)
        np.testing.assert_allclose(pos[i], T[:3, 3], atol=1e-14)
        np.testing.assert_allclose(rot[i], T[:3, :3], atol=1e-14)
        np.testing.assert_allclose(pts[i], T[:3, :3] @ p + T[:3, 3], atol=1e-14)


def test_named_link_poses(model, pykdl_arm):
    q = random_configs(model, 1, seed=6)[0]
    np.testing.assert_allclose(model.fk(q, link="j2n6s300_end_effector"), model.fk(q), atol=1e-14)
    T1 = model.fk(q, link="j2n6s300_link_1")
    assert T1[2, 3] == pytest.approx(0.15675)
    with pytest.raises(ValueError, match="link"):
        model.fk(q, link="no_such_link")


def test_ik_round_trip_with_limits(model):
    Q = random_configs(model, 300, seed=7)
    seed = np.array([0.0, math.pi, math.pi, 0.0, 0.0, 0.0])
    solved = 0
    for i, q in enumerate(Q):
        T = model.fk(q)
        qs, ok = model.ik(T, seed, tol=1e-5, timeout=0.005, seed_rng=i)
        if ok:
            solved += 1
            T2 = model.fk(qs)
            assert np.abs(T2[:3, 3] - T[:3, 3]).max() <= 1e-5
            assert np.abs(T2[:3, :3] - T[:3, :3]).max() <= 2e-5
            assert model.within_limits(qs)
    assert solved >= 299  # the published protocol asks >= 99.9 %


def test_ik_is_deterministic_for_a_seed(model):
    T = model.fk(random_configs(model, 1, seed=8)[0])
    seed = np.array([1.0, 3.0, 2.0, 0.5, 0.5, 0.5])
    a = model.ext.ik(T, seed, 1e-5, 1.0, 42, 60)
    b = model.ext.ik(T, seed, 1e-5, 1.0, 42, 60)
    assert a.ok and b.ok
    np.testing.assert_array_equal(a.q, b.q)
    assert a.iterations == b.iterations


def test_ik_reports_failure_for_unreachable_pose(model):
    T = np.eye(4)
    T[:3, 3] = [3.0, 0.0, 0.5]  # 3 m away: beyond the arm's reach
    q, ok = model.ik(T, np.array([0, math.pi, math.pi, 0, 0, 0]), timeout=0.002)
    assert not ok
    assert q.shape == (6,) and np.all(np.isfinite(q))
