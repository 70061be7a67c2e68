"""The simulated judge sees where the fake arm truly was (Followed.q_true), not its noisy readings: the same
movement gives the same verdict whatever the arm did before (how many readings its sensor noise had already
given), which a resumed session after a restart relies on."""
from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("jaco_teach.kinova_kdl_ext", reason="needs the built extension (make build)")

from jaco_teach.kinova.trajectory import min_jerk_move  # noqa: E402
from jaco_teach.study.arms import SimRig  # noqa: E402
from jaco_teach.study.judge import MinigolfJudge  # noqa: E402


def _swing(rig):
    # from a fixed pose (the fake arm's initial one), as the learner's movements are: not from a reading
    q0 = np.asarray(rig.fake.cfg.initial_position, float)
    goal = q0 + np.deg2rad([25, -10, 8, 20, -15, 30])
    return min_jerk_move(q0, goal, rig.model.max_velocity * 0.8, rate_hz=100.0)


def test_truth_is_recorded_at_the_driver_cycles_and_differs_from_the_readings_by_the_noise():
    rig = SimRig()
    try:
        res = rig.arm.execute(_swing(rig))
        assert res.ok, res.error
        assert res.q_true is not None and res.q_true.shape == res.q.shape
        noise = rig.fake.cfg.noise_position  # rad (config/fake_arm.yaml gives it in deg)
        diff = res.q - res.q_true
        # readings = truth + the sensor noise (and the lag of a reading within its cycle, well below it)
        assert 0.5 * noise < np.std(diff[:10]) < 2.0 * noise
        assert np.max(np.abs(diff)) < 1e-3
    finally:
        rig.close()


def test_the_same_movement_is_judged_the_same_after_a_different_history():
    judge = MinigolfJudge()
    seen = []
    for hold in (0.0, 1.37):
        rig = SimRig()
        try:
            rig.clock.sleep(hold)  # more readings, so the noise stream is elsewhere when the swing runs
            traj = _swing(rig)
            res = rig.arm.execute(traj)
            assert res.ok, res.error
            seen.append((res, judge(res.t, res.q_true), judge(res.t, res.q)))
        finally:
            rig.close()
    (a, out_a, _), (b, out_b, _) = seen
    assert a.q.shape == b.q.shape
    assert np.max(np.abs(a.q - b.q)) > 2e-4  # the readings differ by the sensor noise ...
    # ... where the arm was, by what is left of settling onto the start after 0.2 s (about 1e-6 rad)
    np.testing.assert_allclose(a.q_true, b.q_true, rtol=0, atol=1e-5)
    assert out_a == out_b
