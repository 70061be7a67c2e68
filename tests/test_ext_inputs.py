"""Bad input to the extension gives ValueError naming the argument, never a crash."""
import math

import numpy as np
import pytest

from jaco_teach import kinova_kdl_ext as ext
from jaco_teach.robot.model import ArmModel, load_urdf_spec


@pytest.fixture(scope="module")
def arm():
    return ArmModel().ext


GOOD_Q = np.radians([180, 180, 180, 180, 0, 90])


@pytest.mark.parametrize("call,arg", [
    (lambda a: a.fk(np.zeros(5)), "q"),
    (lambda a: a.fk(np.zeros((6, 1))), "q"),
    (lambda a: a.fk([0, 0, math.nan, 0, 0, 0]), "q"),
    (lambda a: a.fk([0, 0, math.inf, 0, 0, 0]), "q"),
    (lambda a: a.fk("six joints"), "q"),
    (lambda a: a.fk_batch(np.zeros((10, 5))), "q"),
    (lambda a: a.fk_batch(np.zeros(6)), "q"),
    (lambda a: a.point_batch(np.zeros((3, 6)), [0, 0]), "point"),
    (lambda a: a.gravity(np.full(6, np.nan)), "q"),
    (lambda a: a.coriolis(GOOD_Q, np.zeros(7)), "qd"),
    (lambda a: a.forward_dynamics(GOOD_Q, np.zeros(6), [1, 2]), "tau"),
    (lambda a: a.mass_matrix([]), "q"),
    (lambda a: a.jacobian(np.zeros(3)), "q"),
    (lambda a: a.ik(np.eye(3), GOOD_Q), "target"),
    (lambda a: a.ik(np.eye(4), np.zeros(2)), "seed"),
    (lambda a: a.ik(np.eye(4), GOOD_Q, -1.0), "tol"),
    (lambda a: a.ik(np.eye(4), GOOD_Q, 1e-5, 0.0), "timeout"),
    (lambda a: a.ik(np.full((4, 4), np.nan), GOOD_Q), "target"),
    (lambda a: a.ik(np.eye(4), GOOD_Q, 1e-5, 0.01, 0, 0), "max_iterations"),
    (lambda a: a.fk_batch(np.full((9, 6), np.nan)), "q"),
    (lambda a: a.point_batch(np.zeros((3, 6)), [0, 0, np.inf]), "point"),
])
def test_arm_model_rejects_bad_input(arm, call, arg):
    with pytest.raises(ValueError, match=rf"^{arg}: "):
        call(arm)


W = np.zeros(60)
KERNEL = ext.Promp(6, 10, 151, 3.0, 0.06)


@pytest.mark.parametrize("call,arg", [
    (lambda: ext.promp_mean(W, 6, 100, 0.0, 0.05), "duration"),
    (lambda: ext.promp_mean(W, 6, 100, -2.0, 0.05), "duration"),
    (lambda: ext.promp_mean(W, 6, 100, math.nan, 0.05), "duration"),
    (lambda: ext.promp_mean(W, 6, 100, 1.0, 0.0), "sigma"),
    (lambda: ext.promp_mean(W, 6, 1, 1.0, 0.05), "n_steps"),
    (lambda: ext.promp_mean(W, 0, 100, 1.0, 0.05), "n_dof"),
    (lambda: ext.promp_mean(np.zeros(61), 6, 100, 1.0, 0.05), "weights"),
    (lambda: ext.promp_mean(np.r_[W[:-1], np.nan], 6, 100, 1.0, 0.05), "weights"),
    (lambda: ext.promp_sample(W, np.eye(59), np.zeros((2, 60)), 6, 10, 1.0, 0.05), "chol"),
    (lambda: ext.promp_sample(W, np.eye(60), np.zeros((2, 59)), 6, 10, 1.0, 0.05), "eps"),
    (lambda: ext.promp_sample(W, np.eye(60), np.full((2, 60), np.inf), 6, 10, 1.0, 0.05), "eps"),
    (lambda: ext.promp_fit(np.arange(5.0), np.zeros((4, 6)), 3, 0.1, 1e-6), "pos"),
    (lambda: ext.promp_fit(np.array([0.0, 1.0, 1.0]), np.zeros((3, 6)), 3, 0.1, 1e-6), "t"),
    (lambda: ext.promp_fit(np.array([0.0]), np.zeros((1, 6)), 3, 0.1, 1e-6), "t"),
    (lambda: ext.promp_fit(np.arange(5.0), np.zeros((5, 6)), 3, 0.1, -1.0), "ridge"),
    (lambda: ext.promp_fit(np.arange(5.0), np.zeros((5, 6)), 8, 0.1, 0.0), "pos"),
    (lambda: ext.basis(np.linspace(0, 1, 5), 0, 0.1), "n_basis"),
    (lambda: ext.Promp(0, 10, 151, 3.0, 0.06), "n_dof"),
    (lambda: ext.Promp(6, 0, 151, 3.0, 0.06), "n_basis"),
    (lambda: ext.Promp(6, 10, 1, 3.0, 0.06), "n_steps"),
    (lambda: ext.Promp(6, 10, 151, math.inf, 0.06), "duration"),
    (lambda: ext.Promp(6, 10, 151, 3.0, -0.06), "sigma"),
    (lambda: KERNEL.mean(np.zeros(59)), "weights"),
    (lambda: KERNEL.mean(np.zeros((6, 10))), "weights"),
    (lambda: KERNEL.mean(np.r_[W[:-1], np.nan]), "weights"),
    (lambda: KERNEL.mean("sixty weights"), "weights"),
    (lambda: KERNEL.sample(W, np.eye(60), np.zeros(60)), "eps"),
    (lambda: KERNEL.sample(W, np.eye(60), np.zeros((2, 61))), "eps"),
    (lambda: KERNEL.sample(W[:50], np.eye(60), np.zeros((2, 60))), "mean"),
    (lambda: KERNEL.sample(W, np.eye(50), np.zeros((2, 60))), "chol"),
    (lambda: KERNEL.sample(W, np.tril(np.full((60, 60), np.nan)), np.zeros((2, 60))), "chol"),
])
def test_promp_kernels_reject_bad_input(call, arg):
    with pytest.raises(ValueError, match=rf"^{arg}: "):
        call()


def test_model_construction_rejects_bad_segments():
    spec = load_urdf_spec()
    segs = [s.as_ext_dict() for s in spec.segments]
    bad = [dict(s) for s in segs]
    bad[1]["xyz"] = [0, 0]
    with pytest.raises(ValueError, match=r"segments\[1\]\.xyz"):
        ext.ArmModel(bad)
    bad = [dict(s) for s in segs]
    del bad[2]["mass"]
    with pytest.raises(ValueError, match="mass"):
        ext.ArmModel(bad)
    with pytest.raises(ValueError, match="payload"):
        ext.ArmModel(segs, -1.0)
    with pytest.raises(ValueError, match="segments"):
        ext.ArmModel([])


def test_malformed_urdf_is_reported(tmp_path):
    from jaco_teach.robot.model import ModelError
    p = tmp_path / "bad.urdf"
    p.write_text("<robot><link name='a'/>")
    with pytest.raises(ModelError, match="cannot read URDF"):
        load_urdf_spec(p)
    p.write_text("<robot name='r'><link name='j2n6s300_link_base'/></robot>")
    with pytest.raises(ModelError, match="must both exist"):
        load_urdf_spec(p)
