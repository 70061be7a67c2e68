"""The fake arm's plant kernel (kinova_kdl_ext.Plant behind jaco_teach.kinova.plant.ArmPlant) held to its numpy
reference (tests/plant_reference.py): one substep from random states, long runs in every regime (position loop
with feedforward, torque joints floating, sliding and sticking, hard stops), held model terms, bad input."""
import numpy as np
import pytest

from jaco_teach.robot.model import ArmModel, load_urdf_spec
from jaco_teach.kinova.plant import ArmPlant, Friction
from plant_reference import ReferencePlant

STATE = ("q", "qd", "q_target", "ff_velocity", "ff_until", "tau_motor", "tau_ext", "torque_joint")


@pytest.fixture(scope="module")
def model():
    # a body that is not the driver's model, as the fake arm's is
    return ArmModel(load_urdf_spec().scaled_masses([1.04, 0.97, 1.03, 0.95, 1.05, 0.98]))


def _pair(model, model_rate_hz=1000.0, q0=None):
    kw = dict(friction=Friction(np.array([0.8, 0.8, 0.8, 0.3, 0.3, 0.3]), np.array([0.5, 0.5, 0.5, 0.2, 0.2, 0.2]),
                                np.array([0.3, 0.3, 0.3, 0.08, 0.08, 0.08])),
              lower=np.array([-np.inf, np.deg2rad(47), np.deg2rad(19), -np.inf, -np.inf, -np.inf]),
              upper=np.array([np.inf, np.deg2rad(313), np.deg2rad(341), np.inf, np.inf, np.inf]),
              max_velocity=np.deg2rad([36, 36, 36, 48, 48, 48]), max_acceleration=np.full(6, 10.0),
              position_gain=50.0, dt=1e-3, model_rate_hz=model_rate_hz)
    q0 = np.deg2rad([270, 150, 50, 0, 90, 0]) if q0 is None else q0
    return ArmPlant(model, q0, **kw), ReferencePlant(model, q0, **kw)


def _copy_state(src, dst, rng=None):
    for name in STATE:
        setattr(dst, name, np.array(getattr(src, name)))
    dst.t = src.t


def _assert_same(k, r, atol):
    for name in ("q", "qd", "tau_joint"):
        np.testing.assert_allclose(getattr(k, name), getattr(r, name), rtol=0, atol=atol, err_msg=name)
    assert k.t == pytest.approx(r.t, abs=1e-12)


def _random_state(plant, rng, torque_share):
    plant.q = np.deg2rad([270, 150, 50, 0, 90, 0]) + rng.uniform(-0.6, 0.6, 6)
    plant.qd = rng.uniform(-0.6, 0.6, 6) * (rng.random(6) < 0.7)
    plant.q_target = plant.q + rng.uniform(-0.3, 0.3, 6)
    plant.ff_velocity = rng.uniform(-0.5, 0.5, 6)
    plant.ff_until = plant.t + rng.uniform(-0.01, 0.01, 6)
    plant.torque_joint = rng.random(6) < torque_share
    plant.tau_motor = rng.uniform(-3, 3, 6)
    plant.tau_ext = rng.uniform(-2, 2, 6) * (rng.random(6) < 0.5)
    plant._refresh()


@pytest.mark.parametrize("torque_share", [0.0, 0.5, 1.0])
def test_one_substep_matches_the_reference(model, torque_share):
    k, r = _pair(model)
    rng = np.random.default_rng(7)
    for _ in range(300):
        _random_state(r, rng, torque_share)
        _copy_state(r, k)
        k._refresh()
        hk, hr = k.step(1), r.step(1)
        assert hk == hr
        _assert_same(k, r, 1e-12)


def _gravity_float(plant):
    # torque joints given the plant's own gravity torques: they float (and friction holds them)
    plant.tau_motor = plant.gravity()


@pytest.mark.parametrize("model_rate_hz", [1000.0, 250.0])
def test_long_runs_in_every_regime_stay_together(model, model_rate_hz):
    k, r = _pair(model, model_rate_hz)
    rng = np.random.default_rng(3)
    for phase in range(12):
        target = np.deg2rad([270, 150, 50, 0, 90, 0]) + rng.uniform(-0.5, 0.5, 6)
        torque = rng.random(6) < (0.0 if phase < 4 else 0.6)
        ff = rng.uniform(-0.2, 0.2, 6) if phase % 2 else np.zeros(6)
        ext = np.where(torque, rng.uniform(-1.5, 1.5, 6), 0.0) if phase % 3 == 0 else np.zeros(6)
        for p in (k, r):
            p.torque_joint = torque
            p.q_target = np.where(torque, p.q, target)
            p.ff_velocity = ff
            p.ff_until = np.full(6, p.t + 0.05)
            p.tau_ext = ext
        for _ in range(60):  # 300 ms in batches of 5 substeps, as the fake arm steps
            for p in (k, r):
                _gravity_float(p)
            assert k.step(5) == r.step(5)
        # rounding differs in the last bits (sums in another order, LU of another library); stick-slip
        # thresholds let such differences grow a little over 300 ms, so long runs are held to 1e-7
        _assert_same(k, r, 1e-7)


def test_hard_stops_are_reported_once_per_step(model):
    q0 = np.deg2rad([270, 48, 50, 0, 90, 0])
    k, r = _pair(model, q0=q0)
    for p in (k, r):
        p.torque_joint = np.array([False, True, False, False, False, False])
        p.qd = np.array([0, -1.0, 0, 0, 0, 0.0])
        p.tau_motor = p.gravity()
    hk, hr = k.step(40), r.step(40)
    assert hk == hr == [1]
    assert k.q[1] == pytest.approx(np.deg2rad(47)) and k.qd[1] == 0.0
    _assert_same(k, r, 1e-12)


def test_state_views_write_through_and_refuse_wrong_sizes(model):
    k, _ = _pair(model)
    k.q_target[3] = 0.25
    k.step(1)
    assert k._k.q_target[3] == 0.25
    k.tau_ext = np.ones(6)
    assert np.all(k._k.tau_ext == 1.0)
    with pytest.raises(ValueError, match="6 values"):
        k.q = np.zeros(5)


def test_bad_parameters_are_refused_naming_them(model):
    from jaco_teach import kinova_kdl_ext as ext

    good = dict(q0=np.zeros(6), lower=np.full(6, -np.inf), upper=np.full(6, np.inf), vmax=np.ones(6),
                amax=np.ones(6), f_static=np.zeros(6), f_coulomb=np.zeros(6), f_viscous=np.zeros(6),
                stick_velocity=1e-3, kpos=50.0, dt=1e-3, model_every=1)
    ext.Plant(model.ext, **good)
    for key, bad, msg in [("q0", np.full(6, np.nan), "q0"), ("vmax", np.ones(5), "vmax"), ("dt", 0.0, "dt"),
                          ("model_every", 0, "model_every"), ("lower", np.full(6, np.inf), "lower")]:
        with pytest.raises(ValueError, match=msg):
            ext.Plant(model.ext, **{**good, key: bad})
