"""The teach node: ROS services and topics around a ROS-free study Session.

Services (in the node's private namespace, /teach when the node is named ``teach``):
submit_feedback, replay, set_exploration, set_speed, mark_hit, record_control, start_demonstration,
stop_demonstration, load_fallback, start_session, pause_session, stop_session, emergency_stop.
Topics: ~state (jaco_teach/SessionState, latched, on every change), ~outcome
(jaco_teach/MovementOutcome, every judged execution); in: ~gui_heartbeat (jaco_teach/GuiHeartbeat: a
watched GUI silent for config/lab_network.yaml heartbeat.timeout pauses the session, its return resumes
it). Service ~wall_time (jaco_teach/WallTime) for scripts/lab_check's clock offset. Every command
service takes a request_id: a retry with the same id is answered, not applied again.

Parameters (defaults from config/study.yaml): ~participant (required), ~group (1|2), ~lang (de|en),
~n_trials, ~seed (-1 = from the participant id), ~journal_dir, ~arm (sim|driver|kinematic),
~kinematic_time_scale, ~driver_ns, ~judge (sim|none), ~learner (real|fake; fake only for tests),
~real_time (arm sim: pace the simulation at wall-clock speed, for a person at the GUI),
~submit_waits_for_marks (auto|true|false: submit_feedback refused until both movements of the trial are
marked; auto = when ~judge is none).
On start it resumes the participant's journal if there is one.

Time: with ``~arm: sim`` the fake arm, the driver and the session run in lockstep on one simulated clock
that this node publishes on ``/clock`` (launch/sim.launch sets ``use_sim_time``); with ``~arm: driver``
on the driver node's simulated clock when it has one (``<driver_ns>/sim/advance``); otherwise on the
wall clock. The journal's stamps use the same clock, so decision times stay consistent.
"""
from __future__ import annotations

import json
import sys
import threading
import traceback
from typing import Any, Callable

import rospy

from jaco_teach import srv
from jaco_teach.msg import MovementOutcome, SessionState as StateMsg
from jaco_teach.study.interface import Phase, Reply
from jaco_teach.ros.teach_client import outcome_to_msg, state_to_msg
from jaco_teach.study.compose import ArmParts, TeachParams, TeachParts, compose_teach
from jaco_teach.study.session import Session
from jaco_teach.study.settings import load_study_settings


def _param(name: str, default: Any) -> Any:
    return rospy.get_param(f"~{name}", default)


def node_arm(p: TeachParams) -> ArmParts:
    """The session's arm over the driver node (``~arm: driver``), on its simulated clock when it has one
    (``<driver_ns>/sim/advance``), else on the wall clock."""
    from jaco_teach.clock import WallClock
    from jaco_teach.ros.arm import RosDriverArm
    arm = RosDriverArm(p.driver_ns, timeout=p.driver_timeout)
    clock: Any = WallClock(unix=True)
    if f"{p.driver_ns}/sim/advance" in _services():
        from jaco_teach.ros.clock import RemoteSimClock
        clock = RemoteSimClock(f"{p.driver_ns}/sim/advance")
    return ArmParts(arm, arm, None, clock)


def _services() -> set:
    import rosservice
    try:
        return set(rosservice.get_service_list())
    except rosservice.ROSServiceIOException:
        return set()


def publish_joint_states(driver: Any, every: int = 2) -> Any:
    """Publish the in-process driver's joints on /joint_states (every ``every``-th control cycle),
    stamped with the driver's clock."""
    from sensor_msgs.msg import JointState
    from jaco_teach.robot.model import ArmModel
    from jaco_teach.ros.clock import stamp
    names = list(ArmModel.default().joint_names)
    pub = rospy.Publisher("/joint_states", JointState, queue_size=10)
    count = [0]

    def on_sample(sample: Any) -> None:
        count[0] += 1
        if count[0] % every:
            return
        msg = JointState(name=names, position=list(sample.q), velocity=list(sample.qd), effort=list(sample.tau))
        msg.header.stamp = stamp(driver.clock)
        pub.publish(msg)
    driver.add_listener(on_sample)
    return pub


def compose(settings: Any) -> TeachParts:
    """Parameters -> TeachParams -> the ROS-free composition; then the ROS-only parts: the arm over the
    driver node (``~arm: driver``), /clock for a simulated clock this process owns, /joint_states."""
    p = TeachParams.read(_param, settings)
    if p.arm == "driver":
        parts = compose_teach(p, arm=node_arm(p))
    else:
        from jaco_teach.ros.clock import sim_clock_start
        parts = compose_teach(p, sim_start=sim_clock_start() if p.arm == "sim" else 0.0)
    if parts.sim_clock is not None:
        from jaco_teach.ros.clock import ClockPublisher
        parts.closers.append(ClockPublisher(parts.sim_clock))
    if parts.arm.driver is not None:
        publish_joint_states(parts.arm.driver)
    return parts


class TeachNode:
    """Translates services and topics to and from the Session; holds no study logic."""

    def __init__(self, session: Session, export_on_finish: bool) -> None:
        self.session = session
        self.export_on_finish = export_on_finish
        self._exported = False
        self.before_command: Callable[[str], None] = lambda name: None   # the GUI watch hears of a person's command
        self.state_pub = rospy.Publisher("~state", StateMsg, queue_size=50, latch=True)
        self.outcome_pub = rospy.Publisher("~outcome", MovementOutcome, queue_size=50)
        s = session
        self._services = [
            self._serve("submit_feedback", srv.SubmitFeedback,
                        lambda r: s.submit_feedback(r.preference, _flags(r.guidance), _flags(r.correction),
                                                    _flags(r.save_fallback), r.pair_id, request_id=r.request_id)),
            self._serve("replay", srv.Replay, lambda r: s.replay(r.movement, r.pair_id, request_id=r.request_id)),
            self._serve("set_exploration", srv.SetExploration,
                        lambda r: s.set_exploration(r.level, request_id=r.request_id)),
            self._serve("set_speed", srv.SetSpeed, lambda r: s.set_speed(r.factor, request_id=r.request_id),
                        extra=lambda resp: setattr(resp, "applied", s.state().speed)),
            self._serve("mark_hit", srv.MarkHit,
                        lambda r: s.mark_hit(r.movement, r.hit, r.trial, request_id=r.request_id)),
            self._serve("record_control", srv.RecordControl,
                        lambda r: s.record_control(r.name, _json(r.value), request_id=r.request_id)),
        ]
        for name in ("start_demonstration", "stop_demonstration", "load_fallback", "start_session",
                     "pause_session", "stop_session", "emergency_stop"):
            self._services.append(self._serve(name, srv.TeachCommand,
                                              lambda r, n=name: self._command(n, r.request_id)))
        session.subscribe(self._on_state)
        session.subscribe_outcomes(self._on_outcome)

    def _command(self, name: str, request_id: str) -> Reply:
        self.before_command(name)
        return getattr(self.session, name)(request_id=request_id)

    def _serve(self, name: str, srv_type: Any, handler: Callable[[Any], Reply],
               extra: Callable[[Any], None] | None = None) -> rospy.Service:
        resp_type = srv_type._response_class

        def wrapped(req: Any) -> Any:
            # A handler that raises would make rospy answer with an error string and log a trace;
            # the caller gets a Reply with the reason instead, and the node keeps serving.
            try:
                reply = handler(req)
            except Exception as exc:
                rospy.logerr(f"{name}: {traceback.format_exc()}")
                reply = Reply.refuse(f"internal error in {name}: {type(exc).__name__}: {exc}")
            resp = resp_type(ok=reply.ok, message=reply.message)
            if extra is not None:
                extra(resp)
            return resp
        return rospy.Service(f"~{name}", srv_type, wrapped)

    def _on_state(self, st) -> None:
        from jaco_teach.ros.clock import stamp
        self.state_pub.publish(state_to_msg(st, stamp(self.session.clock)))
        if st.phase == Phase.FINISHED and self.export_on_finish and not self._exported:
            self._exported = True
            threading.Thread(target=self._export, daemon=True).start()

    def _export(self) -> None:
        try:
            from jaco_teach.study.export import export_bag, export_csv
            self.session.wait_journal_idle(30.0)     # the last learner snapshot follows the end
            j = self.session.journal.path
            export_bag(j, j.with_suffix(".bag"), overwrite=True)
            export_csv(j, j.with_suffix(".csv"))
            rospy.loginfo(f"teach: exported {j.with_suffix('.bag')} and {j.with_suffix('.csv')}")
        except Exception as exc:   # the journal stays the record; say why the export failed
            rospy.logerr(f"teach: export failed: {exc}")

    def _on_outcome(self, trial: int, movement: int, replay: bool, outcome: Any) -> None:
        self.outcome_pub.publish(outcome_to_msg(outcome, trial, movement, replay))


def _flags(v: Any):
    """Service bool[] -> pair; empty means (False, False); other sizes go to the session to refuse."""
    v = list(v)
    return (False, False) if not v else tuple(bool(x) for x in v)


def _json(text: str) -> Any:
    try:
        return json.loads(text) if text else None
    except ValueError:
        return text


def main(argv: list[str] | None = None) -> int:
    rospy.init_node("teach", argv=argv)
    from jaco_teach.ros.log_bridge import install
    install()             # the Session's and the driver's diagnostics (Python logging) reach rosout
    try:
        parts = compose(load_study_settings())
    except Exception as exc:
        rospy.logfatal(f"teach: cannot start: {exc}")
        return 1
    session = parts.session
    node = TeachNode(session, parts.params.export_on_finish)
    from jaco_teach.ros.lab_link import TeachLink
    link = TeachLink(session)          # GUI heartbeat watch, wall-time service (docs/lab_network.md)
    node.before_command = link.person_acted
    st = session.state()
    rospy.loginfo(f"teach: participant {st.participant}, group {int(st.group)}, journal {st.journal_path}"
                  + (f"; {st.last_message}" if st.resumed else ""))
    def stop_arm() -> None:
        # Leaving mid-movement: the arm holds where it is (the journal resumes the trial later).
        if session.state().phase in (Phase.EXECUTING_1, Phase.EXECUTING_2, Phase.DEMONSTRATING):
            try:
                session.arm.stop()
            except Exception as exc:
                rospy.logwarn(f"teach: stopping the arm on shutdown: {exc}")
    rospy.on_shutdown(stop_arm)
    rospy.spin()
    link.close()
    parts.close()
    del node
    return 0


if __name__ == "__main__":
    sys.exit(main())
