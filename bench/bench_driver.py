"""Driver closed loop on the wall clock, the real-arm path, at 100 Hz and at 333 Hz while the arm executes
back-and-forth trajectories; idle, and with two CPU-bound processes beside it. As with a real arm, the
arm is not in the driver's process: the fake arm runs in its own process (``fake_arm_server``, at a
higher priority where allowed, as hardware is not slowed by a busy host) behind the test stand-in of
Kinova's library (tests/sdk_stub/kinova_stub.c), and the driver reaches it through :class:`SdkLink` and
a real C ABI, as driver_node does with ``link:=sdk``. One row keeps the old set-up for comparison: the
fake arm's 1 kHz plant in a thread of the driver's own process (one GIL for both).
The simulation itself runs in lockstep on simulated time (tests); its speed (simulated seconds per wall
second) is measured here too, idle and loaded, and the stall table of late cycles.

Per rate: achieved rate; cycle start jitter against the schedule (p50 / p99 / max); cycles on time
(started within 20 % of a period of their slot and finished before the next one); replies missed;
CPU of the driver's process as a share of one core. Normal scheduling first (the default); where the
machine allows it, again with the loop thread at SCHED_FIFO 20 (driver.yaml ``realtime_priority``, the
lab option). "late/overrun": cycles that started more than 20 % of a period late / that ran into the
next slot; "missed/lost": replies missing after resends / times feedback was silent for 3 cycles (the
driver stops, holds, and reconnects).
"reading age": how long the reading a cycle acted on had waited on the host since it was read from the
link (median / p99; the old driver left replies in the queue and its reading lagged by up to 1.6 s).
Target: 100 Hz with 99.5 % of cycles on time on the shared 2-core machine. Kinova's own figures:
feedback 10 Hz by default, 40-60 Hz over USB; base loop 100 Hz; direct actuator loops 300-500 Hz.
"""
from __future__ import annotations

import contextlib
import dataclasses
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from timing import table

from jaco_teach.kinova.driver import Driver, DriverError
from jaco_teach.robot.model import ArmModel
from jaco_teach.kinova.settings import DriverConfig, FakeArmConfig
from jaco_teach.kinova.fake_arm_server import serving
from jaco_teach.kinova.sdk_link import SdkLink, SdkLinkConfig
from jaco_teach.kinova.sim import SimArm
from jaco_teach.kinova.trajectory import min_jerk_move

SECONDS = 20.0  # measured per rate
STUB_SRC = Path(__file__).resolve().parent.parent / "tests" / "sdk_stub" / "kinova_stub.c"


@contextlib.contextmanager
def cpu_hogs(n: int):
    """``n`` CPU-bound processes beside the measurement (the busy CI machine), ended afterwards."""
    procs = [subprocess.Popen(["/usr/bin/python3", "-c", "while True: pass"]) for _ in range(n)]
    try:
        yield
    finally:
        for p in procs:
            p.kill()
            p.wait()


@contextlib.contextmanager
def real_arm_path():
    """The fake arm in its own process behind the stand-in of Kinova's library; yields a function that
    opens an :class:`SdkLink` to it (one at a time). The server ends with the block."""
    gcc = shutil.which("gcc")
    if gcc is None:
        raise RuntimeError("gcc is needed to build the stand-in of Kinova's library (Debian: build-essential)")
    work = Path(tempfile.mkdtemp(prefix="bdrv"))  # short: Unix socket paths are limited to 107 bytes
    lib = work / "Kinova.API.CommLayerUbuntu.so"
    subprocess.run([gcc, "-shared", "-fPIC", "-O2", "-o", str(lib), str(STUB_SRC)], check=True)
    sock, ctl = str(work / "arm.sock"), str(work / "arm.ctl")

    old_env = {k: os.environ.get(k) for k in ("KINOVA_STUB_SOCKET", "KINOVA_STUB_MODE")}
    try:
        with serving(sock, ctl) as (_, control):
            os.environ["KINOVA_STUB_SOCKET"] = sock
            os.environ["KINOVA_STUB_MODE"] = "ok"

            # the stand-in arm has no joystick to lose: its warning on every open is noise here
            logging.getLogger("jaco_teach.kinova.sdk").setLevel(logging.ERROR)

            def open_link() -> SdkLink:
                control.call("clear")
                return SdkLink.open(SdkLinkConfig(library=str(lib), activation_settle=0.0))

            yield open_link
    finally:
        for k, v in old_env.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
        shutil.rmtree(work, ignore_errors=True)


@contextlib.contextmanager
def in_process_arm(tag: str):
    """The old set-up: the fake arm's thread in this process on a virtual bus; yields a link factory."""
    model = ArmModel.default()
    sims = []

    def open_link():
        sim = SimArm(f"bench_driver_{tag}_{len(sims)}", FakeArmConfig(), driver_model=model, lockstep=False)
        sims.append(sim)
        return sim.host_link()

    try:
        yield open_link
    finally:
        for sim in sims:
            sim.close()


def _run(open_link, rate: float, seconds: float, priority: int = 0) -> dict:
    model = ArmModel.default()
    link = open_link()
    cfg = dataclasses.replace(DriverConfig().with_rate(rate), realtime_priority=priority)
    drv = Driver(link, model, cfg)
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
    ages = np.array(list(drv.reading_ages)[n0:])
    starts = np.array(list(drv.cycle_starts)[n0:])
    late = np.array(list(drv.cycle_lateness)[n0:len(starts) + n0])
    busy = np.array(list(drv.cycle_busy)[n0:len(starts) + n0])
    missed = drv.missed - missed0
    losses = drv.link_losses - losses0
    stop.set()
    drv.cancel()
    th.join(3.0)
    drv.close()
    link.close()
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
        "reading_age_p50_ms": float(np.percentile(ages, 50) * 1e3),
        "reading_age_p99_ms": float(np.percentile(ages, 99) * 1e3),
    }


def _lockstep_speed(sim_seconds: float) -> dict:
    """Simulated seconds per wall second of the lockstep rig executing back-and-forth moves."""
    model = ArmModel.default()
    sim = SimArm(f"bench_lockstep_{time.monotonic_ns()}", FakeArmConfig(), driver_model=model)
    drv = Driver(sim.host_link(), model, DriverConfig(), clock=sim.clock)
    drv.connect()
    drv.start()
    q0 = drv.joint_state().q
    t0, w0, sign = sim.clock.now(), time.perf_counter(), 1.0
    while sim.clock.now() - t0 < sim_seconds:
        goal = q0 + sign * np.deg2rad([20, 10, -10, 20, 20, 20])
        drv.execute(min_jerk_move(drv.joint_state().q, goal, model.max_velocity * 0.8))
        sign = -sign
    wall = time.perf_counter() - w0
    simt = sim.clock.now() - t0
    drv.close()
    sim.close()
    return {"sim_seconds": simt, "wall_seconds": wall, "speed_x_real_time": simt / wall,
            "ms_per_cycle": wall / (simt * DriverConfig().rate_hz) * 1e3}


def _stall(open_link, speed: float, stall: float) -> tuple[float, bool]:
    """One 30/40 deg move of joints 4 and 6 on the wall clock with one stall of ``stall`` s of the driver's
    loop mid-move: (largest tracking error in deg, stopped on the tracking tolerance)."""
    model = ArmModel.default()
    link = open_link()
    drv = Driver(link, model, DriverConfig())
    drv.connect()
    drv.start()
    try:
        q0 = drv.joint_state().q
        jt = min_jerk_move(q0, q0 + np.deg2rad([0, 0, 0, 30, 0, 40]), model.max_velocity * speed)
        done = []

        def cb(fraction, sample):
            if fraction > 0.4 and not done:
                done.append(1)
                time.sleep(stall)

        res = drv.execute(jt, on_progress=cb)
        return float(np.rad2deg(res.max_tracking_error)), (not res.ok and "tracking" in res.error)
    finally:
        drv.close()
        link.close()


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
    runs = [("sdk", 100.0, 0, 0), ("sdk", 333.0, 0, 0), ("sdk", 100.0, 0, 2)]
    if _can_use_fifo():  # the lab option (driver.yaml realtime_priority); off by default
        runs += [("sdk", 100.0, 20, 0), ("sdk", 333.0, 20, 0), ("sdk", 100.0, 20, 2)]
    runs += [("thread", 100.0, 0, 0)]
    rows = []
    with real_arm_path() as sdk:
        for where, rate, prio, hogs in runs:
            with contextlib.ExitStack() as stack:
                open_link = sdk if where == "sdk" else stack.enter_context(in_process_arm(f"{rate:.0f}"))
                with cpu_hogs(hogs):
                    r = _run(open_link, rate, SECONDS, prio)
            key = (f"closed_loop_{rate:.0f}hz" + (f"_fifo{prio}" if prio else "") + (f"_{hogs}hogs" if hogs else "")
                   + ("_in_process" if where == "thread" else ""))
            results[key] = r
            rows.append(("own process (SDK link)" if where == "sdk" else "thread, same process",
                         f"{rate:.0f} Hz", "normal" if not prio else f"FIFO {prio}",
                         "idle" if not hogs else f"{hogs} CPU hogs",
                         f"{r['rate_achieved_hz']:.1f}",
                         f"{r['jitter_p50_ms']:.3f}", f"{r['jitter_p99_ms']:.3f}", f"{r['jitter_max_ms']:.2f}",
                         f"{r['busy_p99_ms']:.2f}", f"{r['on_time_pct']:.2f} %", f"{r['late_starts']}/{r['ran_into_next_slot']}",
                         f"{r['missed_replies']}/{r['link_losses']}",
                         f"{r['reading_age_p50_ms']:.3f}/{r['reading_age_p99_ms']:.3f}",
                         f"{r['cpu_pct_of_one_core']:.0f} %"))
    print(table(rows, ("fake arm", "target", "scheduling", "load", "achieved Hz", "jitter p50 ms", "p99 ms", "max ms", "busy p99 ms",
                       "on time", "late/overrun", "missed/lost", "age p50/p99 ms", "CPU")))
    rows = []
    for hogs in (0, 2):
        with cpu_hogs(hogs):
            r = _lockstep_speed(30.0)
        results[f"lockstep_speed_{hogs}hogs"] = r
        rows.append(("idle" if not hogs else f"{hogs} CPU hogs", f"{r['sim_seconds']:.1f}", f"{r['wall_seconds']:.1f}",
                     f"{r['speed_x_real_time']:.2f}x", f"{r['ms_per_cycle']:.2f}"))
    print("\nlockstep simulation (fake arm + driver on simulated time, executing moves):")
    print(table(rows, ("load", "simulated s", "wall s", "speed", "wall ms per 10 ms cycle")))
    rows, stalls = [], {}
    with real_arm_path() as sdk:
        for stall in (0.10, 0.25, 0.50, 1.00):
            cells = [f"{stall:.2f} s"]
            for speed in (0.5, 1.0):
                errs = [_stall(sdk, speed, stall) for _ in range(2)]
                stalls[f"{speed}_{stall}"] = errs
                cells.append(f"{max(e for e, _ in errs):.2f} deg, {sum(s for _, s in errs)} of 2 stopped")
            rows.append(tuple(cells))
    results["stall_table"] = stalls
    print("\none stall of the wall-clock loop mid-move (largest tracking error; stopped on the 5 deg tolerance):")
    print(table(rows, ("stall", "half speed", "full speed")))
    r100 = results["closed_loop_100hz"]
    results["target_100hz_on_time_met"] = bool(r100["on_time_pct"] >= 99.5)
    print(f"target (100 Hz, normal scheduling, >= 99.5 % of cycles on time): "
          f"{'met' if results['target_100hz_on_time_met'] else 'NOT met'}")


if __name__ == "__main__":
    main({})
