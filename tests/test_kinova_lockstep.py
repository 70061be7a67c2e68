"""The lockstep simulation: fake arm, link and driver on one simulated clock (kinova/sim.py, clock.py).

What it promises: simulated time moves only when something needs it, the plant integrates exactly the
time the clock moves, readings are never stale, and the same scenario gives the same bytes whatever
else the host is doing.
"""
import itertools
import threading
import time

import numpy as np
import pytest

from jaco_teach.clock import SimClock
from jaco_teach.kinova.driver import Driver, Mode
from jaco_teach.robot.model import ArmModel
from kinova_rig import make_rig
from jaco_teach.kinova.settings import DriverConfig, FakeArmConfig
from jaco_teach.kinova.sim import SimArm
from jaco_teach.kinova.trajectory import TrajectoryError, check_request_size, min_jerk_move, validate_trajectory

_ids = itertools.count()
MODEL = ArmModel.default()
D = np.deg2rad
PERIOD = DriverConfig().period


@pytest.fixture
def rig():
    sim, drv = make_rig()
    yield sim, drv
    drv.close()
    sim.close()


def test_sim_clock_stands_still_without_demand_and_sleeps_advance_it():
    clock = SimClock(5.0)
    seen = []
    clock.on_advance(seen.append)
    clock.sleep(0.25)  # no stepper: the sleeper moves the clock itself
    assert clock.now() == pytest.approx(5.25) and seen == [pytest.approx(5.25)]
    evt = threading.Event()
    assert not clock.wait(evt, 1.0) and clock.now() == pytest.approx(6.25)
    assert clock.run_until(lambda: clock.now() > 6.5, 1.0, step=0.1)


def test_time_stands_still_while_nothing_waits(rig):
    sim, drv = rig
    t, cycles = sim.clock.now(), drv.cycles
    time.sleep(0.2)  # wall time: the host thinking is not simulated time
    assert sim.clock.now() == t and drv.cycles == cycles
    sim.clock.sleep(0.5)
    assert sim.clock.now() == pytest.approx(t + 0.5, abs=PERIOD)
    assert drv.cycles - cycles == pytest.approx(50, abs=1)
    # the plant integrated exactly the clock's time, in whole substeps
    assert sim.fake.time == pytest.approx(sim.clock.now() - sim.fake._t0, abs=1e-9)


def test_readings_stay_fresh_over_a_minute_of_holding(rig):
    # The old driver kept the first reply per joint and left the rest in the receive queue: after 60 s
    # its reading lagged the arm by 1.6 s. Now every cycle drains what arrived and nothing is left over.
    sim, drv = rig
    left = []  # frames still queued for the host at the end of each cycle (read in the loop thread)
    drv.add_listener(lambda smp: left.append(sim._links[0].inner._bus.pending()))
    n0 = len(drv.reading_ages)
    sim.clock.sleep(60.0)
    ages = list(drv.reading_ages)[n0:]
    assert len(ages) >= 5990
    assert max(ages) < PERIOD
    assert drv.stale_replies == 0
    assert len(left) >= 5990 and max(left) == 0  # nothing left behind, ever
    assert drv.status().link_ok and drv.status().mode == Mode.HOLD


def test_late_replies_are_used_not_left_behind(rig):
    # 15 ms latency: replies land in the next cycle; they are drained and used, never queued up
    sim, drv = rig
    sim.fake.set_faults(latency=0.015)
    left = []
    drv.add_listener(lambda smp: left.append(sim._links[0].inner._bus.pending()))
    n0 = len(drv.reading_ages)
    sim.clock.sleep(5.0)
    ages = list(drv.reading_ages)[n0 + 10:]
    assert max(ages) < 2 * PERIOD
    assert max(left[10:]) == 0
    assert drv.status().link_ok


@pytest.mark.parametrize("drop", [0.1, 0.3, 0.5])
def test_dropped_frames_track_or_stop_safely(drop):
    sim, drv = make_rig(FakeArmConfig(seed=7))
    try:
        sim.fake.set_faults(drop_rate=drop)
        q0 = drv.joint_state().q
        jt = min_jerk_move(q0, q0 + D([12, 8, -8, 12, 12, -12]), MODEL.max_velocity * 0.7)
        res = drv.execute(jt)
        # whatever the loss: no command step beyond the speed limit, and no tracking error beyond the tolerance
        if len(res.q_cmd) > 1:
            steps = np.abs(np.diff(res.q_cmd, axis=0))
            assert np.all(steps <= MODEL.max_velocity * 2 * PERIOD + 1e-9)
        assert res.max_tracking_error <= DriverConfig().tracking_tolerance
        if drop <= 0.1:
            assert res.ok, res.error
        elif not res.ok:
            assert "no feedback" in res.error
        sim.fake.set_faults(drop_rate=0.0)
        assert sim.clock.run_until(lambda: drv.status().mode == Mode.HOLD and drv.status().link_ok, 2.0)
        q_hold = sim.fake.snapshot()["q"]
        sim.clock.sleep(0.5)
        assert np.max(np.abs(sim.fake.snapshot()["q"] - q_hold)) < D(0.5)
    finally:
        drv.close()
        sim.close()


def _scenario(hog: bool) -> tuple:
    """One fixed scenario: a move, dropped and corrupted frames, a demonstration with a push, a fault."""
    stop = threading.Event()
    hogs = []
    if hog:  # busy threads in this process: they take the interpreter and the cores, not simulated time
        def spin():
            x = 0
            while not stop.is_set():
                x += 1
        hogs = [threading.Thread(target=spin, daemon=True) for _ in range(2)]
        for th in hogs:
            th.start()
    sim, drv = make_rig(FakeArmConfig(seed=3))
    try:
        q0 = drv.joint_state().q
        sim.fake.set_faults(drop_rate=0.05, corrupt_rate=0.02)
        r1 = drv.execute(min_jerk_move(q0, q0 + D([20, -10, 10, 25, -20, 30]), MODEL.max_velocity * 0.8))
        sim.fake.set_faults(drop_rate=0.0, corrupt_rate=0.0)
        drv.start_demonstration()
        sim.fake.set_external_torque([2.0, 0, 0, 0, 0, 0])
        sim.clock.sleep(0.7)
        sim.fake.set_external_torque(np.zeros(6))
        sim.clock.sleep(0.3)
        rec = drv.stop_demonstration()
        r2 = drv.move_to(q0)
        return (r1.q.tobytes(), r1.q_cmd.tobytes(), r1.ok, rec.q.tobytes(), r2.q.tobytes(),
                sim.fake.plant.q.tobytes(), sim.clock.now(), drv.cycles, sim.fake.log.sent)
    finally:
        stop.set()
        drv.close()
        sim.close()


def test_same_scenario_same_bytes_at_any_load():
    quiet = _scenario(hog=False)
    busy = _scenario(hog=True)
    assert quiet == busy


def test_huge_requests_are_refused_before_any_conversion():
    cfg = DriverConfig()
    with pytest.raises(TrajectoryError, match="100000 points, more than the allowed 20000"):
        check_request_size(100_000, 10.0, max_points=cfg.max_trajectory_points,
                           max_duration=cfg.max_trajectory_duration)
    with pytest.raises(TrajectoryError, match="lasts 500.0 s"):
        check_request_size(10, 500.0, max_points=cfg.max_trajectory_points, max_duration=cfg.max_trajectory_duration)
    with pytest.raises(TrajectoryError, match="not finite"):
        check_request_size(10, float("nan"), max_points=10, max_duration=10)
    t = np.linspace(0, 100, 30_001)
    q = np.tile(np.array(cfg.home), (t.size, 1))
    with pytest.raises(TrajectoryError, match="30001 points"):
        validate_trajectory((t, q), lower=MODEL.lower, upper=MODEL.upper, max_velocity=MODEL.max_velocity,
                            max_duration=120, max_points=cfg.max_trajectory_points)


def test_sim_bus_carries_frames_in_order_to_every_other_end_only():
    # below the rig on purpose: the rig's own bus, which SimArm's lockstep relies on
    import can

    from jaco_teach.kinova.sim import SimBus, SimChannel

    wire = SimChannel("t")
    a, b, c = SimBus(wire), SimBus(wire), SimBus(wire)
    frames = [can.Message(arbitration_id=i, data=bytes([i] * 16), is_extended_id=True, is_fd=True, timestamp=0.5 * i)
              for i in range(3)]
    for f in frames:
        a.send(f)
    assert a.recv(0.0) is None  # not to itself
    got_b = [b.recv(0.0) for _ in range(3)]
    assert [f.arbitration_id for f in got_b] == [0, 1, 2] and [f.timestamp for f in got_b] == [0.0, 0.5, 1.0]
    assert [c.recv(0.0).arbitration_id for _ in range(3)] == [0, 1, 2]
    assert b.recv(0.0) is None
    c.shutdown()
    a.send(frames[0])
    assert b.recv(0.0).arbitration_id == 0
    with pytest.raises(can.CanOperationError):
        c.send(frames[0])
    a.shutdown()
    b.shutdown()


def test_a_sleeper_is_released_in_the_cycle_its_deadline_falls_in_while_the_stepper_is_busy():
    # A stepper with work to do (an execution) never blocks between cycles; a woken sleeper must still get
    # out before the next cycle starts. Before the hand-over, it found the clock cycling every time it
    # looked and slept through the whole move (a 0.3 s sleep ended 2 s later, when the move did).
    from jaco_teach.clock import SimClock

    clock = SimClock()
    period, stop = 0.01, threading.Event()
    started = []
    clock.on_advance(lambda t: started.append(t))

    def stepper():
        clock.attach_stepper()
        try:
            while not stop.is_set():
                # busy once it has started, until 2 s: what an execution makes the driver's loop
                clock.sleep_until(clock.now() + period, busy=lambda: bool(started) and clock.now() < 2.0,
                                  stop=stop.is_set)
        finally:
            clock.detach_stepper()

    th = threading.Thread(target=stepper, daemon=True)
    th.start()
    try:
        t0 = clock.now()  # the clock stands still until someone waits: this is the sleep's start
        woke = clock.sleep(0.3)
        assert t0 + 0.3 - 1e-9 <= woke <= t0 + 0.3 + period + 1e-9
        woke2 = clock.sleep(0.5)
        assert woke + 0.5 - 1e-9 <= woke2 <= clock.now()
    finally:
        stop.set()
        clock.notify()
        th.join(5.0)
