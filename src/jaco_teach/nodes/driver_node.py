"""ROS node around :class:`jaco_teach.kinova.driver.Driver`: parameters in, topics and services out.

Topics: ``/joint_states`` (sensor_msgs/JointState, URDF names, every control cycle), ``~status``
(jaco_teach/DriverStatus, latched, ``~status_rate``), ``~progress`` (DriverProgress, every cycle while
executing), ``~result`` (DriverResult, latched).
Services: ``~execute`` (DriverExecute; ``wait`` blocks until done), ``~cancel`` (DriverCancel),
``~home``, ``~stop``, ``~start_demonstration``, ``~clear_fault`` (std_srvs/Trigger),
``~stop_demonstration`` (DemoStop, returns the recording), ``~set_gravity_scale`` (DriverSetGravityScale).
With ``~link: fake`` the fake arm runs in this process on an in-process CAN bus, in lockstep with the
driver on one simulated clock that this node publishes on ``/clock`` (run every node with
``use_sim_time``; ``~real_time`` paces it against the wall clock), and adds ``~fake_arm/state``
(DriverFakeArmState), ``~fake_arm/inject`` (DriverFakeArmFault) and ``~sim/advance`` (DriverSimAdvance:
let simulated time pass).

Parameters: ``~link`` (fake | can | sdk, see ``kinova.link_factory``), ``~interface`` (python-can
interface, e.g. socketcan), ``~channel``, ``~config``/``~transport``/``~library`` (sdk link), ``~rate`` (Hz, overrides driver.yaml; 0 = keep), ``~driver_config`` and
``~fake_arm_config`` (YAML paths; empty = the package's), ``~payload`` (kg), ``~gravity_scale``
(-1 = driver.yaml), ``~status_rate`` (Hz), ``~publish_fingers`` (finger joints at 0 for the URDF),
``~real_time`` (fake link: pace the simulation at wall-clock speed).
"""
from __future__ import annotations

import itertools
import sys
import threading
import time

import numpy as np
import rospy
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger, TriggerResponse

from jaco_teach.msg import DriverFakeArmState, DriverProgress, DriverResult, DriverStatus, JointRecording
from jaco_teach.srv import (DemoStop, DemoStopResponse, DriverCancel, DriverCancelResponse, DriverExecute,
                            DriverExecuteResponse, DriverFakeArmFault, DriverFakeArmFaultResponse,
                            DriverSetGravityScale, DriverSetGravityScaleResponse, DriverSimAdvance,
                            DriverSimAdvanceResponse)

from jaco_teach.config import ConfigError
from jaco_teach.kinova.compose import DriverParams, compose_driver
from jaco_teach.kinova.driver import DriverError, Mode
from jaco_teach.kinova.fault_requests import apply_fault
from jaco_teach.kinova.link import LinkError
from jaco_teach.kinova.trajectory import TrajectoryError, check_request_size
from jaco_teach.robot.model import urdf_moving_joints
from jaco_teach.ros.clock import ClockPublisher, sim_clock_start, stamp
from jaco_teach.ros.convert import result_to_msg, trajectory_from_msg



class DriverNode:
    """Owns the link (and the fake arm in simulation), the Driver, and the ROS interfaces."""

    def __init__(self, params: DriverParams) -> None:
        self.params = params
        parts = compose_driver(params, sim_start=sim_clock_start() if params.link == "fake" else 0.0)
        self.parts = parts
        self.cfg, self.model, self.link, self.driver, self.sim = parts.cfg, parts.model, parts.link, parts.driver, parts.sim
        self.joint_names = list(self.model.joint_names)
        self.publish_fingers = params.publish_fingers
        # the URDF's other moving joints (the fingers), published at 0 so robot_state_publisher has them all
        fingers = [j for j in urdf_moving_joints() if j not in self.joint_names]
        self.clock_pub = ClockPublisher(parts.clock) if parts.clock is not None else None
        self._goal_ids = itertools.count(1)
        self._goal = 0
        self._goal_lock = threading.Lock()

        self.js_pub = rospy.Publisher("/joint_states", JointState, queue_size=10)
        self.status_pub = rospy.Publisher("~status", DriverStatus, queue_size=2, latch=True)
        self.progress_pub = rospy.Publisher("~progress", DriverProgress, queue_size=10)
        self.result_pub = rospy.Publisher("~result", DriverResult, queue_size=2, latch=True)
        self._js = JointState(name=self.joint_names + (fingers if self.publish_fingers else []))
        self._pad = [0.0] * (len(fingers) if self.publish_fingers else 0)

    # -- start-up --------------------------------------------------------------------------------
    def connect(self) -> bool:
        """Try until the arm answers (or ROS shuts down); then start the loop and the interfaces."""
        while not rospy.is_shutdown():
            try:
                self.driver.connect()
                break
            except (DriverError, LinkError) as exc:
                rospy.logwarn_throttle(5.0, f"driver: waiting for the arm: {exc}")
                self._publish_status()
                time.sleep(0.5)  # wall clock: retrying a real arm (a simulated one answers at once)
        if rospy.is_shutdown():
            return False
        self.driver.add_listener(self._on_cycle)
        self.driver.start()
        rospy.loginfo(f"driver: connected at {self.cfg.rate_hz:.0f} Hz; joints "
                      f"{np.round(np.rad2deg(self.driver.joint_state().q), 1).tolist()} deg")
        srv = rospy.Service
        srv("~execute", DriverExecute, self._execute)
        srv("~cancel", DriverCancel, self._cancel)
        srv("~home", Trigger, lambda req: self._trigger(self._home))
        srv("~stop", Trigger, lambda req: self._trigger(self.driver.stop))
        srv("~start_demonstration", Trigger, lambda req: self._trigger(self.driver.start_demonstration))
        srv("~clear_fault", Trigger, lambda req: self._trigger(self.driver.clear_fault))
        srv("~stop_demonstration", DemoStop, self._stop_demo)
        srv("~set_gravity_scale", DriverSetGravityScale, self._set_gscale)
        if self.sim is not None:
            self.fake_pub = rospy.Publisher("~fake_arm/state", DriverFakeArmState, queue_size=5)
            srv("~fake_arm/inject", DriverFakeArmFault, self._inject)
            srv("~sim/advance", DriverSimAdvance, self._advance)
            rospy.Timer(rospy.Duration(0.02), lambda ev: self._publish_fake())
        rospy.Timer(rospy.Duration(1.0 / self.params.status_rate), lambda ev: self._publish_status())
        return True

    def shutdown(self) -> None:
        """Leave torque mode, stop the loop, close the link and the fake arm."""
        self.parts.close()
        if self.clock_pub is not None:
            self.clock_pub.close()

    # -- publishing ------------------------------------------------------------------------------
    def _on_cycle(self, s) -> None:
        js = self._js
        js.header.stamp = stamp(self.driver.clock)
        js.position = list(s.q) + self._pad
        js.velocity = list(s.qd) + self._pad
        js.effort = list(s.tau) + self._pad
        self.js_pub.publish(js)

    def _publish_status(self) -> None:
        st = self.driver.status()
        msg = DriverStatus(mode=st.mode.value, link_ok=st.link_ok, fault=st.fault, message=st.message,
                           rate_hz=st.rate_hz, cycles=st.cycles, missed_replies=st.missed_replies,
                           rejected_replies=st.rejected_replies, overruns=st.overruns)
        msg.header.stamp = stamp(self.driver.clock)
        self.status_pub.publish(msg)

    def _publish_fake(self) -> None:
        r = self.sim.fake.report()
        self.fake_pub.publish(DriverFakeArmState(
            time=r.time, position=list(r.position), velocity=list(r.velocity), torque_mode=r.torque_mode,
            fault=r.fault, commands_received=r.commands_received, last_motion_time=r.last_motion_time,
            commands_at_last_motion=r.commands_at_last_motion, last_target_change_time=r.last_target_change_time,
            commands_at_last_target_change=r.commands_at_last_target_change, dropped=r.dropped,
            corrupted=r.corrupted, limit_violations=r.limit_violations,
            max_torque_command=list(r.max_torque_command),
            mode_events=[f"{t:.3f} {j} {m} {why}" for t, j, m, why in r.mode_events]))

    # -- services --------------------------------------------------------------------------------
    @staticmethod
    def _trigger(fn) -> TriggerResponse:
        try:
            fn()
        except (DriverError, TrajectoryError, ValueError) as exc:
            return TriggerResponse(success=False, message=str(exc))
        return TriggerResponse(success=True, message="ok")

    def _home(self) -> None:
        res = self.driver.home()
        if not res.ok:
            raise DriverError(f"home failed: {res.error}")

    def _execute(self, req) -> DriverExecuteResponse:
        try:
            pts = req.trajectory.points
            check_request_size(len(pts), pts[-1].time_from_start.to_sec() if pts else 0.0,
                               max_points=self.cfg.max_trajectory_points,
                               max_duration=self.cfg.max_trajectory_duration)
            t, q, qd = trajectory_from_msg(req.trajectory, self.joint_names)
        except TrajectoryError as exc:
            return DriverExecuteResponse(ok=False, message=str(exc))
        gid = next(self._goal_ids)

        def progress(fraction, sample):
            self.progress_pub.publish(DriverProgress(goal_id=gid, fraction=fraction, position=list(sample.q),
                                                     time_from_start=fraction * float(t[-1] - t[0])))

        outcome: dict = {}

        def run():
            with self._goal_lock:
                self._goal = gid
            try:
                res = self.driver.execute((t, q, qd), on_progress=progress, approach=req.approach)
                if self.sim is not None and len(res.t):
                    res.q_true = self.sim.true_positions(res.t_start + np.asarray(res.t))
                outcome["result"] = res
                self.result_pub.publish(result_to_msg(gid, res))
            except (DriverError, TrajectoryError) as exc:
                outcome["error"] = str(exc)
            finally:
                with self._goal_lock:
                    if self._goal == gid:
                        self._goal = 0

        if req.wait:
            run()
        else:
            th = threading.Thread(target=run, daemon=True)
            th.start()
            # answer once the driver took it (or refused it); wall clock: this waits for a thread
            end = time.monotonic() + 5.0
            while th.is_alive() and self.driver.status().mode != Mode.EXECUTING and time.monotonic() < end:
                time.sleep(0.005)
            if not th.is_alive() and "error" in outcome:
                return DriverExecuteResponse(ok=False, message=outcome["error"], goal_id=gid)
            return DriverExecuteResponse(ok=True, message="accepted", goal_id=gid)
        if "error" in outcome:
            return DriverExecuteResponse(ok=False, message=outcome["error"], goal_id=gid)
        res = outcome["result"]
        return DriverExecuteResponse(ok=res.ok, message=res.error, goal_id=gid, result=result_to_msg(gid, res))

    def _cancel(self, req) -> DriverCancelResponse:
        with self._goal_lock:
            current = self._goal
        if current == 0:
            return DriverCancelResponse(ok=False, message="no execution is running")
        if req.goal_id not in (0, current):
            return DriverCancelResponse(ok=False, message=f"goal {req.goal_id} is not running (goal {current} is)")
        self.driver.cancel()
        return DriverCancelResponse(ok=True, message=f"goal {current} cancelled")

    def _stop_demo(self, req) -> DemoStopResponse:
        try:
            rec = self.driver.stop_demonstration()
        except DriverError as exc:
            return DemoStopResponse(ok=False, message=str(exc))
        msg = JointRecording(joint_names=self.joint_names, time_from_start=list(map(float, rec.t)),
                             positions=list(map(float, np.ravel(rec.q))), message=rec.message)
        return DemoStopResponse(ok=True, message=rec.message, recording=msg)

    def _set_gscale(self, req) -> DriverSetGravityScaleResponse:
        try:
            self.driver.set_gravity_scale(req.scale)
        except ValueError as exc:
            return DriverSetGravityScaleResponse(ok=False, message=str(exc))
        return DriverSetGravityScaleResponse(ok=True, message=f"gravity scale {req.scale}")

    def _advance(self, req) -> DriverSimAdvanceResponse:
        if not 0.0 <= req.duration <= 60.0:
            return DriverSimAdvanceResponse(ok=False, message=f"duration must be within 0..60 s, got {req.duration}",
                                            time=self.sim.clock.now())
        self.sim.clock.sleep(req.duration)
        return DriverSimAdvanceResponse(ok=True, message="ok", time=self.sim.clock.now(),
                                        fake_time=self.sim.fake.time)

    def _inject(self, req) -> DriverFakeArmFaultResponse:
        f = self.sim.fake
        try:
            message = apply_fault(f, req.fault, req.value, req.values, req.joint, req.kind)
        except ValueError as exc:
            return DriverFakeArmFaultResponse(ok=False, message=str(exc))
        return DriverFakeArmFaultResponse(ok=True, message=message, time=f.time, commands_received=f.log.received)


def main(argv=None) -> int:
    """Entry point of ``scripts/driver_node``."""
    rospy.init_node("driver")
    from jaco_teach.ros.log_bridge import install
    install()     # the driver's and the link's diagnostics (Python logging) reach rosout
    # the control loop shares the interpreter with rospy's threads: switch threads more often than the
    # default 5 ms so a 3 ms cycle is not held up by another thread's time slice
    sys.setswitchinterval(0.0005)
    try:
        node = DriverNode(DriverParams.read(lambda name, default: rospy.get_param(f"~{name}", default)))
    except (ConfigError, LinkError, ValueError) as exc:
        rospy.logfatal(f"driver: {exc}")
        return 1
    rospy.on_shutdown(node.shutdown)
    if node.connect():
        rospy.spin()
    return 0
