"""The driver against the fake arm on the simulation rig's in-process CAN bus (kinova.sim.SimArm), no ROS.
Faults come from the fake arm only.

The rig runs in lockstep on a simulated clock (kinova/sim.py): every wait below is simulated time, so
no verdict depends on how busy the host is. Outcomes are checked on the fake arm's own record (its
time, its received commands).
"""
import itertools
import threading

import numpy as np

import pytest

from jaco_teach.kinova import protocol as p
from jaco_teach.kinova.driver import Driver, DriverError, Mode
from jaco_teach.robot.model import ArmModel
from kinova_rig import make_rig
from jaco_teach.kinova.settings import DriverConfig, FakeArmConfig
from jaco_teach.kinova.sim import SimArm
from jaco_teach.kinova.trajectory import TrajectoryError, min_jerk_move

_ids = itertools.count()
MODEL = ArmModel.default()
D = np.deg2rad


@pytest.fixture
def rig():
    sim, drv = make_rig()
    _current.append(sim)
    yield sim, drv
    _current.pop()
    drv.close()
    sim.close()


_current = []


def wait_for(pred, timeout=3.0):
    """Let simulated time pass until ``pred()`` (at most ``timeout`` simulated s)."""
    return _current[-1].clock.run_until(pred, timeout)


def small_move(drv, delta_deg, duration=None):
    q0 = drv.joint_state().q
    jt = min_jerk_move(q0, q0 + D(delta_deg), MODEL.max_velocity * 0.7)
    return jt


def test_connect_fails_clearly_without_arm():
    sim = SimArm(f"test_kinova_driver_{next(_ids)}", FakeArmConfig(), driver_model=MODEL)
    sim.fake.set_faults(deaf=True)
    drv = Driver(sim.host_link(), MODEL, DriverConfig(connect_timeout=0.05), clock=sim.clock)
    try:
        with pytest.raises(DriverError, match=r"joint 1 \(0x10\).*did not answer a position request"):
            drv.connect()
        with pytest.raises(DriverError, match="before connect"):
            drv.start()
    finally:
        sim.close()


def test_trajectory_executed_within_tolerance(rig):
    sim, drv = rig
    jt = small_move(drv, [8, -6, 6, 10, -10, 12])
    fractions = []
    res = drv.execute(jt, on_progress=lambda f, s: fractions.append(f))
    assert res.ok, res.error
    assert res.max_tracking_error < D(3.0)
    truth = sim.fake.snapshot()["q"]
    assert np.max(np.abs(truth - jt.q[-1])) < D(1.0)
    assert fractions[-1] == 1.0 and np.all(np.diff(fractions) >= 0)
    assert res.q.shape == (len(res.t), 6) and res.t[-1] >= jt.duration
    assert drv.status().mode == Mode.HOLD


def test_a_stalled_loop_slows_the_trajectory_instead_of_rushing_the_arm(rig):
    # A progress callback that holds the loop once for 0.25 s of simulated time mid-move stands for a
    # busy or paused host (the plant runs on without commands). Were the stream to jump ahead, the
    # limiter would run the arm at its speed limit to catch up (twice this move's speed, 6 deg and more
    # of tracking error). bench/bench_driver.py measures the same on the wall clock.
    sim, drv = rig
    q0 = drv.joint_state().q
    jt = min_jerk_move(q0, q0 + D([0, 0, 0, 30, 0, 40]), MODEL.max_velocity * 0.5)
    stalled = []

    def stall(fraction, sample):
        if fraction > 0.4 and not stalled:
            stalled.append(fraction)
            sim.clock.sleep(0.25)  # from the loop thread: a late cycle

    res = drv.execute(jt, on_progress=stall)
    assert res.ok, res.error
    assert stalled and res.held_back >= 0.2
    assert res.max_tracking_error < D(2.5)
    # no command moves faster than the trajectory's own fastest stretch, stall or not
    v_traj = np.max(np.abs(np.diff(jt.q, axis=0)) / np.diff(jt.t)[:, None], axis=0)
    v_cmd = np.abs(np.diff(res.q_cmd, axis=0)) / np.diff(res.t)[:, None]
    assert np.all(v_cmd <= v_traj * 1.01 + 1e-9)
    assert np.max(np.abs(sim.fake.snapshot()["q"] - jt.q[-1])) < D(1.0)


def test_bad_trajectories_refused_with_reasons(rig):
    sim, drv = rig
    q0 = drv.joint_state().q
    t = np.linspace(0, 1, 11)
    q = np.tile(q0, (11, 1))
    bad = q.copy()
    bad[4, 2] = np.nan
    with pytest.raises(TrajectoryError, match="NaN"):
        drv.execute((t, bad))
    with pytest.raises(TrajectoryError, match=r"shape \(11, 6\)"):
        drv.execute((t, q[:, :5]))
    beyond = q.copy()
    beyond[:, 1] = np.linspace(q0[1], MODEL.upper[1] + 0.1, 11)
    with pytest.raises(TrajectoryError, match="joint 2 .*beyond its limit"):
        drv.execute((np.linspace(0, 30, 11), beyond))
    fast = q.copy()
    fast[:, 0] = np.linspace(q0[0], q0[0] + 1.0, 11)  # 1 rad in 1 s: above 36 deg/s
    with pytest.raises(TrajectoryError, match="joint 1 would move at 57.3 deg/s"):
        drv.execute((t, fast))
    with pytest.raises(TrajectoryError, match="increase strictly"):
        drv.execute((np.r_[0, 0.5, 0.5, t[3:]], q))
    far = np.tile(q0 + D([0, 0, 10, 0, 0, 0]), (11, 1))
    with pytest.raises(DriverError, match="starts 10.0 deg away from the arm on joint 3"):
        drv.execute((t, far))
    with pytest.raises(TrajectoryError, match="6 finite"):
        drv.move_to([0, 1, 2])
    # nothing of the above reached the arm as motion
    assert np.max(np.abs(sim.fake.snapshot()["q"] - q0)) < D(0.05)


def test_commands_stay_inside_limits_and_speed():
    start = np.array(FakeArmConfig().initial_position)
    start[2] = MODEL.upper[2] - D(6.0)
    sim, drv = make_rig(FakeArmConfig(initial_position=tuple(start)))
    _current.append(sim)
    try:
        goal = drv.joint_state().q.copy()
        goal[2] = MODEL.upper[2]  # exactly on the limit: allowed, but sent 1 deg inside it
        res = drv.move_to(goal, 1.0)
        assert res.ok, res.error
        cmds = [c for c in list(sim.fake.log.commands) if c[1] == 2]
        assert max(c[2] for c in cmds) <= MODEL.upper[2] - D(1.0) + 1e-6
        assert sim.fake.log.limit_violations == 0
        # a hold target far away (as after a stop mid-motion) is approached within the speed limit too
        steps = np.abs(np.diff([c[2] for c in cmds]))
        assert steps.max() <= MODEL.max_velocity[2] * 2 * DriverConfig().period + 1e-6
    finally:
        drv.close()
        sim.close()


def test_demonstration_floats_records_and_stops(rig):
    sim, drv = rig
    drv.start_demonstration()
    assert drv.status().mode == Mode.DEMONSTRATION
    assert all(sim.fake.snapshot()["torque_mode"])
    q0 = sim.fake.snapshot()["q"]
    t0 = sim.fake.time
    wait_for(lambda: sim.fake.time - t0 > 1.5)
    drift = np.abs(sim.fake.snapshot()["q"] - q0)
    assert drift.max() < D(0.5), np.rad2deg(drift)
    sim.fake.set_external_torque([2.5, 0, 0, 0, 0, 0])
    wait_for(lambda: sim.fake.time - t0 > 2.0)
    sim.fake.set_external_torque(np.zeros(6))
    wait_for(lambda: sim.fake.time - t0 > 2.3)  # let go; friction brings it to rest
    rec = drv.stop_demonstration()
    assert drv.status().mode == Mode.HOLD
    assert not any(sim.fake.snapshot()["torque_mode"])
    assert rec.q.shape == (len(rec.t), 6) and len(rec.t) > 150
    assert np.rad2deg(rec.q[-1, 0] - rec.q[0, 0]) > 5.0
    assert np.all(np.diff(rec.t) > 0)
    # holding where the hand left it, in position mode
    q_end = sim.fake.snapshot()["q"]
    wait_for(lambda: sim.fake.time - t0 > 2.8)
    assert np.max(np.abs(sim.fake.snapshot()["q"] - q_end)) < D(0.5)
    with pytest.raises(DriverError, match="no demonstration to stop"):
        drv.stop_demonstration()


def test_without_compensation_the_arm_sags(rig):
    sim, drv = rig
    drv.set_gravity_scale(0.0)
    q0 = sim.fake.snapshot()["q"]
    drv.start_demonstration()
    t0 = sim.fake.time
    wait_for(lambda: sim.fake.time - t0 > 0.5)
    sag = np.abs(sim.fake.snapshot()["q"] - q0)
    drv.stop()
    # uncompensated, the arm falls (compensated it drifts under 0.5 deg in 1.5 s, test above) until the
    # driver's speed rule stops it, before any joint passes its speed limit
    assert sag.max() > D(0.5), np.rad2deg(sag)
    assert drv.status().mode == Mode.HOLD


def _track_peak_speed(sim):
    peak = np.zeros(6)

    def hook(t):
        np.maximum(peak, np.abs(sim.fake.plant.qd), out=peak)
    sim.clock.on_advance(hook)
    return peak


def test_a_hard_push_ends_the_demonstration_once_a_joint_nears_its_limit(rig):
    # 8 N m on joint 1 (0.16 kg m^2 here) accelerates it by 50 rad/s^2: faster than any braking from a
    # 100 Hz loop can hold, so the driver ends the demonstration in the cycle the joint passes 95 % of
    # its limit, and position mode brings it back under the limit and to rest
    sim, drv = rig
    seen = []
    drv.add_listener(lambda smp: seen.append((drv.status().mode, abs(smp.qd[0]))))
    drv.start_demonstration()
    sim.fake.set_external_torque([8.0, 0, 0, 0, 0, 0])
    assert wait_for(lambda: drv.status().mode != Mode.DEMONSTRATION, 2.0)
    sim.fake.set_external_torque(np.zeros(6))
    assert "demonstration ended" in drv.status().message and "joint 1" in drv.status().message
    exit_speed = DriverConfig().torque.exit_speed_fraction * MODEL.max_velocity[0]
    in_demo = [v for m, v in seen if m == Mode.DEMONSTRATION]
    assert in_demo and sum(v > exit_speed for v in in_demo) <= 1  # ended in the first such cycle
    assert wait_for(lambda: abs(sim.fake.snapshot()["qd"][0]) < 1e-3, 2.0)
    assert not any(sim.fake.snapshot()["torque_mode"])
    rec = drv.stop_demonstration()
    assert "deg/s" in rec.message and len(rec.t) >= 2


def test_braking_holds_a_moderate_push_below_the_limit(rig):
    sim, drv = rig
    peak = np.zeros(6)
    sim.clock.on_advance(lambda t: np.maximum(peak, np.abs(sim.fake.plant.qd), out=peak))
    drv.start_demonstration()
    sim.fake.set_external_torque([3.0, 0, 0, 0, 0, 0])  # a hand pushing the arm round
    sim.clock.sleep(1.5)
    assert drv.status().mode == Mode.DEMONSTRATION  # braked, not ended
    brake = DriverConfig().torque.brake_speed_fraction * MODEL.max_velocity[0]
    assert brake < peak[0] < DriverConfig().torque.exit_speed_fraction * MODEL.max_velocity[0], np.rad2deg(peak)
    sim.fake.set_external_torque(np.zeros(6))
    rec = drv.stop_demonstration()
    assert np.rad2deg(rec.q[-1, 0] - rec.q[0, 0]) > 20.0


def test_refused_switch_says_why_and_holds(rig):
    sim, drv = rig
    sim.fake.set_faults(torque_sensor_offset=[0, 0, 2.0, 0, 0, 0])
    with pytest.raises(DriverError, match=r"joint 3 \(0x12\) refused torque mode \(reply 0\).*zero-torque"):
        drv.start_demonstration()
    st = drv.status()
    assert st.mode == Mode.HOLD and "refused torque mode" in st.message
    assert not any(sim.fake.snapshot()["torque_mode"])


def test_handshake_under_dropped_frames_never_leaves_a_joint_in_torque_mode(rig):
    sim, drv = rig
    sim.fake.set_faults(drop_rate=0.15)
    outcomes = []
    for _ in range(6):
        try:
            drv.start_demonstration()
        except DriverError as exc:
            outcomes.append(str(exc))
            assert drv.status().mode == Mode.HOLD
            assert not any(sim.fake.snapshot()["torque_mode"]), exc
        else:
            outcomes.append("ok")
            assert all(sim.fake.snapshot()["torque_mode"])
            drv.stop()
            assert drv.status().mode in (Mode.HOLD, Mode.LOST)
            assert wait_for(lambda: drv.status().mode == Mode.HOLD)
    assert any(o == "ok" for o in outcomes), outcomes


def test_drop_out_of_torque_mode_detected(rig):
    sim, drv = rig
    drv.start_demonstration()
    # the arm's own watchdog fires between two of our cycles: a real drop-out, seen by polling
    sim.fake.cfg = type(sim.fake.cfg)(**{**sim.fake.cfg.__dict__, "watchdog_timeout": 0.004})
    assert wait_for(lambda: drv.status().mode == Mode.HOLD)
    assert "left torque mode by itself" in drv.status().message
    rec = drv.stop_demonstration()
    assert "watchdog" in rec.message


def test_silence_stops_motion_within_50ms_of_arm_time(rig):
    sim, drv = rig
    fake = sim.fake
    jt = small_move(drv, [30, 0, 0, 0, 0, 0])
    results = []
    th = threading.Thread(target=lambda: results.append(drv.execute(jt)))
    th.start()
    assert wait_for(lambda: fake.snapshot()["qd"][0] > D(10))
    t_silent = fake.time
    n_silent = fake.log.received
    fake.set_faults(silent=True)
    th.join(5.0)
    res = results[0]
    assert not res.ok and "no feedback" in res.error
    assert drv.status().mode == Mode.LOST and not drv.status().link_ok
    wait_for(lambda: fake.time - t_silent > 0.4)
    # the driver stops commanding motion within 50 ms of arm time ...
    assert fake.log.last_target_change_t - t_silent <= 0.05
    # ... i.e. within 5 cycles of 6 position commands (plus their resends)
    assert fake.log.last_target_change_received - n_silent <= 5 * 6 * (1 + DriverConfig().retries)
    # and the arm comes to rest once its actuators have braked (at most 36 deg/s at 200 deg/s^2)
    braking = MODEL.max_velocity[0] / fake.cfg.max_acceleration
    assert fake.log.last_motion_t - fake.log.last_target_change_t <= braking + 0.03
    assert np.max(np.abs(fake.snapshot()["qd"])) < 1e-3
    fake.set_faults(silent=False)
    assert wait_for(lambda: drv.status().mode == Mode.HOLD)
    assert drv.status().link_ok and "restored" in drv.status().message


def test_ten_percent_dropped_frames_still_track(rig):
    sim, drv = rig
    sim.fake.set_faults(drop_rate=0.1)
    jt = small_move(drv, [10, 8, -8, 10, 10, 10])
    res = drv.execute(jt)
    assert res.ok, res.error
    assert sim.fake.log.dropped > 50
    assert drv.status().link_ok


def test_corrupted_frames_rejected_and_tracking_holds(rig):
    sim, drv = rig
    sim.fake.set_faults(corrupt_rate=0.05)
    jt = small_move(drv, [10, 0, 0, -10, 0, 0])
    res = drv.execute(jt)
    assert res.ok, res.error
    assert sim.fake.log.corrupted > 20
    assert np.max(np.abs(res.q - res.q_cmd)) < D(3.0)


def test_fault_during_demonstration_keeps_recording(rig):
    sim, drv = rig
    drv.start_demonstration()
    t0 = sim.fake.time
    wait_for(lambda: sim.fake.time - t0 > 0.3)
    sim.fake.inject_hardware_error(1, p.ErrorKind.TORQUE)
    assert wait_for(lambda: drv.status().mode == Mode.FAULT)
    assert "joint 2 (0x11) reported error TORQUE" in drv.status().message
    assert wait_for(lambda: not any(sim.fake.snapshot()["torque_mode"]))
    rec = drv.stop_demonstration()
    assert len(rec.t) > 10 and "TORQUE" in rec.message
    drv.clear_fault()
    assert drv.status().mode == Mode.HOLD


def test_connect_succeeds_once_the_arm_answers():
    sim = SimArm(f"test_kinova_driver_{next(_ids)}", FakeArmConfig(), driver_model=MODEL)
    sim.fake.set_faults(deaf=True)
    drv = Driver(sim.host_link(), MODEL, DriverConfig(connect_timeout=0.05), clock=sim.clock)
    try:
        with pytest.raises(DriverError):
            drv.connect()
        sim.fake.set_faults(deaf=False)
        drv.connect()
        assert drv.status().mode == Mode.HOLD and drv.status().link_ok
        assert np.allclose(drv.joint_state().q, FakeArmConfig().initial_position, atol=D(0.05))
    finally:
        sim.close()


@pytest.mark.parametrize("latency", [0.004, 0.015])
def test_latency_still_tracks(rig, latency):
    # 4 ms: beyond one attempt's wait, answered by the resends; 15 ms: replies land in the next cycle
    sim, drv = rig
    sim.fake.set_faults(latency=latency)
    res = drv.execute(small_move(drv, [10, 0, -6, 0, 8, 0]))
    assert res.ok, res.error
    assert drv.status().link_ok


def test_hardware_error_stops_and_clear_fault_recovers(rig):
    sim, drv = rig
    sim.fake.inject_hardware_error(3, p.ErrorKind.TEMPERATURE)
    assert wait_for(lambda: drv.status().mode == Mode.FAULT)
    st = drv.status()
    assert st.fault and "joint 4 (0x13) reported error TEMPERATURE" in st.message
    with pytest.raises(DriverError, match="fault mode"):
        drv.home()
    drv.clear_fault()
    assert drv.status().mode == Mode.HOLD and not drv.status().fault
    res = drv.execute(small_move(drv, [0, 0, 0, 5, 0, 0]))
    assert res.ok, res.error


def test_bus_error_surfaces_as_driver_error(rig):
    sim, drv = rig
    sim._buses[-1].shutdown()  # the host's bus dies under the running driver
    assert wait_for(lambda: drv.status().mode == Mode.LOST)
    assert "link error" in drv.status().message
    with pytest.raises(DriverError, match="lost mode"):
        drv.start_demonstration()
    with pytest.raises(DriverError, match="link error"):
        drv.clear_fault()
    n = drv.cycles
    assert wait_for(lambda: drv.cycles > n + 5)  # the loop keeps running, it does not hang


def test_callbacks_may_call_the_driver(rig):
    sim, drv = rig
    stopped = []

    def progress(fraction, sample):
        if fraction > 0.3 and not stopped:
            drv.stop()  # from the loop thread itself: must not deadlock
            stopped.append(fraction)

    res = drv.execute(small_move(drv, [20, 0, 0, 0, 0, 0]), on_progress=progress)
    assert stopped and res.cancelled and not res.ok


def test_rates_up_to_333_hz_and_config_validation():
    from jaco_teach.config import ConfigError
    from jaco_teach.kinova.settings import driver_config_from_dict

    with pytest.raises(ConfigError, match="rate_hz"):
        driver_config_from_dict({"rate_hz": 500})
    with pytest.raises(ConfigError, match="unknown key"):
        driver_config_from_dict({"rate": 100})
    with pytest.raises(ConfigError, match="kp"):
        driver_config_from_dict({"torque": {"kp": [1, 2, 3]}})
    with pytest.raises(ConfigError, match="resume_acceleration_deg"):
        driver_config_from_dict({"resume_acceleration_deg": 0})
    assert driver_config_from_dict({"resume_acceleration_deg": 100}).resume_acceleration == pytest.approx(D(100))
    sim, drv = make_rig(drv_cfg=DriverConfig().with_rate(333))
    try:
        c0 = sim.fake.log.by_command.get(0x14, 0)
        t0 = sim.fake.time
        sim.clock.sleep(0.5)
        per_s = (sim.fake.log.by_command.get(0x14, 0) - c0) / 6 / (sim.fake.time - t0)
        # simulated time: every cycle is on time, so the arm hears exactly the configured rate (the
        # wall-clock rate a host achieves is measured in bench/bench_driver.py)
        assert per_s == pytest.approx(333.3, rel=0.02)
        assert drv.status().link_ok
    finally:
        drv.close()
        sim.close()
