"""Driver closed loop (issue 4): the driver and the fake arm in one process on a python-can virtual bus,
as in simulation, at 100 Hz and at 333 Hz, while the arm executes back-and-forth trajectories.

Per rate: achieved rate; cycle start jitter against the schedule (p50 / p99 / max); cycles on time
(started within 20 % of a period of their slot and finished before the next one); replies missed;
CPU of the whole process (driver + fake arm with its 1 kHz plant) as a share of one core. Normal
scheduling first (the default); where the machine allows it, again with the loop thread at SCHED_FIFO
20 (driver.yaml ``realtime_priority``, the lab option). "late/overrun": cycles that started more than
20 % of a period late / that ran into the next slot; "missed/lost": replies missing after resends /
times feedback was silent for 3 cycles (the driver stops, holds, and reconnects).
Target: 100 Hz with 99.5 % of cycles on time on the shared 2-core machine. Kinova's own figures:
feedback 10 Hz by default, 40-60 Hz over USB; base loop 100 Hz; direct actuator loops 300-500 Hz.
"""
from __future__ import annotations

import dataclasses
import os
import sys
import threading
import time

import numpy as np

from timing import table

from jaco_teach.kinova.driver import Driver, DriverError
from jaco_teach.kinova.model import ArmModel
from jaco_teach.kinova.settings import DriverConfig, FakeArmConfig
from jaco_teach.kinova.sim import SimArm
from jaco_teach.kinova.trajectory import min_jerk_move

SECONDS = 20.0  # measured per rate


def _run(rate: float, seconds: float, priority: int = 0) -> dict:
    model = ArmModel.default()
    sim = SimArm(f"bench_driver_{rate:.0f}_{priority}", FakeArmConfig(), driver_model=model)
    cfg = dataclasses.replace(DriverConfig().with_rate(rate), realtime_priority=priority)
    drv = Driver(sim.host_link(), model, cfg)
    drv.connect()
    drv.start()
    stop = threading.Event()

    def motion():
        q0 = drv.joint_state().q
        sign = 1.0
        while not stop.is_set():
            goal = q0 + sign * np.deg2rad([20, 10, -10, 20, 20, 20])
            try:
                drv.execute(min_jerk_move(drv.joint_state().q, goal, model.max_velocity * 0.8, rate_hz=rate))
            except DriverError:  # lost feedback (counted below): wait for the reconnect and go on
                time.sleep(0.05)
            sign = -sign

    th = threading.Thread(target=motion, daemon=True)
    time.sleep(0.5)  # settle before measuring
    th.start()
    n0 = len(drv.cycle_starts)
    missed0 = drv.missed
    losses0 = drv.link_losses
    cpu0, wall0 = time.process_time(), time.perf_counter()
    time.sleep(seconds)
    cpu1, wall1 = time.process_time(), time.perf_counter()
    starts = np.array(list(drv.cycle_starts)[n0:])
    late = np.array(list(drv.cycle_lateness)[n0:len(starts) + n0])
    busy = np.array(list(drv.cycle_busy)[n0:len(starts) + n0])
    missed = drv.missed - missed0
    losses = drv.link_losses - losses0
    stop.set()
    drv.cancel()
    th.join(3.0)
    drv.close()
    sim.close()
    period = 1.0 / rate
    k = min(len(late), len(busy))
    on_time = (late[:k] <= 0.2 * period) & (late[:k] + busy[:k] <= period)
    return {
        "rate_target_hz": rate,
        "realtime_priority": priority,
        "rate_achieved_hz": (len(starts) - 1) / (starts[-1] - starts[0]),
        "cycles": int(len(starts)),
        "jitter_p50_ms": float(np.percentile(np.abs(late), 50) * 1e3),
        "jitter_p99_ms": float(np.percentile(np.abs(late), 99) * 1e3),
        "jitter_max_ms": float(np.max(np.abs(late)) * 1e3),
        "busy_p99_ms": float(np.percentile(busy, 99) * 1e3),
        "on_time_pct": float(100.0 * on_time.mean()),
        "late_starts": int(np.sum(late[:k] > 0.2 * period)),
        "ran_into_next_slot": int(np.sum(late[:k] + busy[:k] > period)),
        "missed_replies": int(missed),
        "link_losses": int(losses),
        "cpu_pct_of_one_core": float(100.0 * (cpu1 - cpu0) / (wall1 - wall0)),
    }


def _can_use_fifo() -> bool:
    try:
        old = os.sched_getscheduler(0), os.sched_getparam(0)
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
        os.sched_setscheduler(0, old[0], old[1])
        return True
    except (OSError, AttributeError):
        return False


def main(results: dict) -> None:
    # as in the node: a 3 ms cycle must not wait out another thread's default 5 ms time slice
    sys.setswitchinterval(0.0005)
    runs = [(100.0, 0), (333.0, 0)]
    if _can_use_fifo():  # the lab option (driver.yaml realtime_priority); off by default
        runs += [(100.0, 20), (333.0, 20)]
    rows = []
    for rate, prio in runs:
        r = _run(rate, SECONDS, prio)
        key = f"closed_loop_{rate:.0f}hz" + (f"_fifo{prio}" if prio else "")
        results[key] = r
        rows.append((f"{rate:.0f} Hz", "normal" if not prio else f"FIFO {prio}", f"{r['rate_achieved_hz']:.1f}",
                     f"{r['jitter_p50_ms']:.3f}", f"{r['jitter_p99_ms']:.3f}", f"{r['jitter_max_ms']:.2f}",
                     f"{r['busy_p99_ms']:.2f}", f"{r['on_time_pct']:.2f} %", f"{r['late_starts']}/{r['ran_into_next_slot']}",
                     f"{r['missed_replies']}/{r['link_losses']}", f"{r['cpu_pct_of_one_core']:.0f} %"))
    print(table(rows, ("target", "scheduling", "achieved Hz", "jitter p50 ms", "p99 ms", "max ms", "busy p99 ms",
                       "on time", "late/overrun", "missed/lost", "CPU")))
    r100 = results["closed_loop_100hz"]
    results["target_100hz_on_time_met"] = bool(r100["on_time_pct"] >= 99.5)
    print(f"target (100 Hz, normal scheduling, >= 99.5 % of cycles on time): "
          f"{'met' if results['target_100hz_on_time_met'] else 'NOT met'}")


if __name__ == "__main__":
    main({})
