"""Forward/inverse kinematics of the extension against PyKDL and Kinova's own DH model."""
import math

import numpy as np
import pytest

from jaco_teach import kinova_kdl_ext as ext
from jaco_teach.robot.model import ArmModel, load_urdf_spec
from reference_kernels import (EXACT_STEPS, PyKdlArm, fk_batch_numpy, fk_numpy, kinova_dh_fk, pose_error,
                               random_configs, steps_from_spec)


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


@pytest.fixture(params=[1, 0], ids=["avx2", "portable"])
def simd_mode(request):
    # Paths the CPU lacks fall back to the next one down; each available one is held to the reference.
    ext._set_simd_level(request.param)
    yield ext.simd_level()
    ext._set_simd_level(2)


def test_urdf_angles_are_written_to_double_precision():
    # Every origin angle and limit that is a whole number of degrees is that number to the last bit:
    # ten-digit multiples of pi moved the end effector by about 1e-9 m.
    spec = load_urdf_spec()
    values = [v for s in spec.segments for v in s.rpy]
    values += [v for s in spec.movable if s.limited for v in (s.lower, s.upper)]
    values += [s.velocity for s in spec.movable]
    whole = 0
    for v in values:
        deg = math.degrees(v)
        if abs(deg - round(deg)) < 1e-6:
            whole += 1
            assert v == math.radians(round(deg)) or v == -math.radians(-round(deg)), v
    assert whole >= 20


def test_fk_matches_a_model_built_from_exact_constants(model):
    # An independent numpy chain with exact multiples of math.pi (not read from the URDF).
    for q in random_configs(model, 300, seed=21):
        np.testing.assert_allclose(model.fk(q), fk_numpy(q, EXACT_STEPS), rtol=0, atol=1e-12)


@pytest.mark.parametrize("n", [1, 3, 4, 5, 64, 65, 1000])
def test_batch_fk_matches_the_numpy_reference(model, simd_mode, n):
    Q = random_configs(model, n, seed=22 + n)
    pos, rot = model.fk_batch(Q)
    pos_r, rot_r = fk_batch_numpy(Q, steps_from_spec(model.spec))
    np.testing.assert_allclose(pos, pos_r, rtol=0, atol=1e-13)
    np.testing.assert_allclose(rot, rot_r, rtol=0, atol=1e-13)
    p = np.array([0.02, -0.01, 0.25])
    np.testing.assert_allclose(model.point_batch(Q, p), pos_r + rot_r @ p, rtol=0, atol=1e-13)


def test_batch_fk_of_large_angles(model, simd_mode):
    # Beyond the vector sincos's range (1e6 rad) the batch takes the C library's path; both stay right.
    rng = np.random.default_rng(23)
    for scale in (50.0, 1e5, 3e6):
        Q = random_configs(model, 40, seed=24)
        Q[:, [0, 3, 4, 5]] += rng.uniform(-scale, scale, (40, 4))
        pos, rot = model.fk_batch(Q)
        for i in range(0, 40, 7):
            T = fk_numpy(Q[i], steps_from_spec(model.spec))
            np.testing.assert_allclose(pos[i], T[:3, 3], rtol=0, atol=1e-9)
            np.testing.assert_allclose(rot[i], T[:3, :3], rtol=0, atol=1e-9)


def test_batch_fk_of_a_chain_with_tilted_axes_and_dense_origins(simd_mode):
    # The Jaco has z axes and origins by multiples of 90 degrees (mostly); the general paths of the
    # batch kernel are held to KDL on a chain that has neither.
    spec = load_urdf_spec()
    segs = [s.as_ext_dict() for s in spec.segments]
    segs[2]["axis"] = [0.0, 1.0, 0.0]
    segs[3]["axis"] = [0.6, 0.0, 0.8]
    segs[4]["rpy"] = [0.3, -0.2, 1.1]
    arm = ext.ArmModel(segs)
    Q = np.random.default_rng(25).uniform(-3, 3, (37, 6))
    pos, rot = arm.fk_batch(Q)
    pts = arm.point_batch(Q, [0.1, 0.0, -0.05])
    for i, q in enumerate(Q):
        T = arm.fk_kdl(q)
        np.testing.assert_allclose(pos[i], T[:3, 3], rtol=0, atol=1e-13)
        np.testing.assert_allclose(rot[i], T[:3, :3], rtol=0, atol=1e-13)
        np.testing.assert_allclose(pts[i], T[:3, :3] @ [0.1, 0.0, -0.05] + T[:3, 3], rtol=0, atol=1e-13)
        np.testing.assert_allclose(arm.jacobian(q), arm.jacobian_kdl(q), rtol=0, atol=1e-12)


def _far_seed(model, q, rng):
    # A seed at least 3 rad (joint-space distance, turns of continuous joints folded) from q.
    lo = np.where(model.limited, model.lower, -np.pi)
    hi = np.where(model.limited, model.upper, np.pi)
    while True:
        s = rng.uniform(lo, hi)
        d = np.where(model.limited, s - q, np.remainder(s - q + np.pi, 2 * np.pi) - np.pi)
        if np.linalg.norm(d) >= 3.0:
            return s


@pytest.mark.parametrize("far", [False, True], ids=["mid_seed", "far_seed"])
def test_ik_round_trip_with_limits(model, simd_mode, far):
    # A budget of restarts, not of time: the verdict does not depend on how busy the machine is. Each
    # answer is checked with the exact-constant reference FK, component by component.
    Q = random_configs(model, 300, seed=7)
    mid = np.array([0.0, math.pi, math.pi, 0.0, 0.0, 0.0])
    rng = np.random.default_rng(8)
    for i, q in enumerate(Q):
        T = fk_numpy(q, EXACT_STEPS)
        seed = _far_seed(model, q, rng) if far else mid
        r = model.ext.ik(T, seed, 1e-5, 10.0, i, 60, 300)
        assert r.ok, i
        dp, dr = pose_error(fk_numpy(np.asarray(r.q), EXACT_STEPS), T)
        assert dp <= 1e-5 and dr <= 1e-5
        assert model.within_limits(r.q)
        assert np.all(np.abs(np.asarray(r.q) - seed)[~model.limited] <= math.pi + 1e-12)


def test_ik_is_deterministic_for_a_seed(model, simd_mode):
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
    r = model.ext.ik(T, np.array([0, math.pi, math.pi, 0, 0, 0]), 1e-5, 10.0, 0, 60, 4)
    assert not r.ok and r.restarts == 4
    assert r.pos_error > 1.0  # the best it found, still about 2 m short
