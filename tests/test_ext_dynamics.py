"""Gravity, mass matrix and Coriolis terms of the extension against PyKDL and physics."""
import numpy as np
import pytest

from jaco_teach.robot.model import ArmModel, load_urdf_spec
from reference_kernels import PyKdlArm, random_configs


@pytest.fixture(scope="module")
def model():
    return ArmModel()


@pytest.fixture(scope="module")
def ref():
    return PyKdlArm(load_urdf_spec())


def test_gravity_mass_coriolis_match_pykdl(model, ref):
    rng = np.random.default_rng(11)
    for q in random_configs(model, 50, seed=10):
        qd = rng.uniform(-0.8, 0.8, 6)
        np.testing.assert_allclose(model.gravity(q), ref.gravity(q), atol=1e-10)
        np.testing.assert_allclose(model.mass_matrix(q), ref.mass_matrix(q), atol=1e-10)
        np.testing.assert_allclose(model.coriolis(q, qd), ref.coriolis(q, qd), atol=1e-10)


def test_gravity_is_the_gradient_of_potential_energy(model):
    # g(q) = dV/dq with V = sum m_i g z_com_i: an independent check of sign and magnitude.
    spec = model.spec

    def potential(q):
        v = 0.0
        for s in spec.movable:
            T = model.fk(q, link=s.link)
            v += s.mass * 9.81 * (T[:3, :3] @ np.array(s.com) + T[:3, 3])[2]
        return v

    q = random_configs(model, 1, seed=12)[0]
    h = 1e-6
    grad = np.array([(potential(q + h * e) - potential(q - h * e)) / (2 * h) for e in np.eye(6)])
    np.testing.assert_allclose(model.gravity(q), grad, atol=1e-6)


def test_horizontal_arm_loads_the_shoulder(model):
    g = model.gravity(np.radians([180, 270, 180, 180, 0, 90]))
    # Arm (0.99 kg) and the rest stretched out sideways: several N m on joint 2, none on joint 1.
    assert abs(g[1]) > 10.0
    assert abs(g[0]) < 1e-9


def test_payload_adds_its_weight(model):
    q = np.radians([180, 270, 180, 180, 0, 90])
    heavy = ArmModel(payload=0.5)
    J = model.jacobian(q)
    expected = model.gravity(q) + J[:3, :].T @ np.array([0.0, 0.0, 0.5 * 9.81])
    np.testing.assert_allclose(heavy.gravity(q), expected, atol=1e-9)


def test_mass_matrix_is_symmetric_positive_definite(model):
    for q in random_configs(model, 20, seed=13):
        M = model.mass_matrix(q)
        np.testing.assert_allclose(M, M.T, atol=1e-12)
        assert np.all(np.linalg.eigvalsh(M) > 0)


def test_forward_dynamics_inverts_the_equation_of_motion(model):
    rng = np.random.default_rng(14)
    q = random_configs(model, 1, seed=15)[0]
    qd, qdd = rng.uniform(-0.5, 0.5, 6), rng.uniform(-1, 1, 6)
    tau = model.mass_matrix(q) @ qdd + model.coriolis(q, qd) + model.gravity(q)
    np.testing.assert_allclose(model.forward_dynamics(q, qd, tau), qdd, atol=1e-9)


def test_scaled_masses_change_gravity_proportionally(model):
    spec = load_urdf_spec().scaled_masses([1.05] * 6)
    heavier = ArmModel(spec)
    q = random_configs(model, 1, seed=16)[0]
    np.testing.assert_allclose(heavier.gravity(q), 1.05 * model.gravity(q), rtol=1e-9, atol=1e-12)
    with pytest.raises(ValueError, match="scales"):
        load_urdf_spec().scaled_masses([1.0] * 5)
