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
~n_trials, ~seed (-1 = from the participant id), ~journal_dir, ~arm (sim|can|driver|kinematic),
~can_interface, ~can_channel (arm can),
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
import math
import sys
import threading
import traceback
from typing import Any, Callable

import rospy

from jaco_teach import srv
from jaco_teach.msg import MovementOutcome, SessionState as StateMsg
from jaco_teach.study.interface import Group, Phase, Reply
from jaco_teach.study.journal import Journal, journal_path
from jaco_teach.study.ros_client import outcome_to_msg, state_to_msg
from jaco_teach.study.session import Session, SessionConfig
from jaco_teach.study.settings import load_study_settings, submit_waits


def _log(level: str, text: str) -> None:
    {"error": rospy.logerr, "warn": rospy.logwarn}.get(level, rospy.loginfo)(text)


def _param(name: str, default: Any) -> Any:
    return rospy.get_param(f"~{name}", default)


def build_arm(kind: str, settings: Any):
    """The session's arm, what owns it (closed on shutdown), the in-process driver and the clock:
    sim = fake arm + driver in this process on an in-process CAN bus (real protocol bytes), lockstep on a
    SimClock published on /clock; can = the driver in this process on a real python-can bus
    (~can_interface, ~can_channel); driver = the driver node over ROS (~driver_ns), on its simulated
    clock when it has one; kinematic = ideal arm, no driver.
    Returns (arm, owner or None, driver or None, clock)."""
    from jaco_teach.clock import WallClock
    wall = WallClock(unix=True)
    if kind == "kinematic":
        from jaco_teach.study.ports import KinematicArm
        return (KinematicArm(time_scale=float(_param("kinematic_time_scale", settings.kinematic_time_scale))),
                None, None, wall)
    if kind == "sim":
        from jaco_teach.clock import SimClock
        from jaco_teach.nodes.ros_clock import ClockPublisher, sim_clock_start
        from jaco_teach.study.arms import SimRig
        tol = float(_param("sim_tracking_tolerance_deg", settings.sim_tracking_tolerance_deg))
        clock = SimClock(sim_clock_start(), real_time=bool(_param("real_time", settings.real_time)))
        rig = SimRig(tracking_tolerance=math.radians(tol), clock=clock)
        return rig.arm, _Closing(rig, ClockPublisher(clock)), rig.driver, clock
    if kind == "can":
        from jaco_teach.study.arms import CanRig
        rig = CanRig(str(_param("can_interface", "socketcan")), str(_param("can_channel", "can0")))
        return rig.arm, rig, rig.driver, wall
    if kind == "driver":
        from jaco_teach.study.ros_arm import RosDriverArm
        ns = str(_param("driver_ns", settings.driver_ns)).rstrip("/")
        arm = RosDriverArm(ns, timeout=float(_param("driver_timeout", settings.driver_timeout)))
        clock = wall
        if f"{ns}/sim/advance" in _services():
            from jaco_teach.nodes.ros_clock import RemoteSimClock
            clock = RemoteSimClock(f"{ns}/sim/advance")
        return arm, arm, None, clock
    raise ValueError(f"~arm must be sim, can, driver or kinematic, got {kind!r}")


class _Closing:
    """Closes its parts in order (the rig, then its /clock publisher)."""

    def __init__(self, *parts: Any) -> None:
        self.parts = parts

    def close(self) -> None:
        for p in self.parts:
            p.close()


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
    from jaco_teach.kinova.model import ArmModel
    from jaco_teach.nodes.ros_clock import stamp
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


def build_session(settings: Any) -> Session:
    """Session from the node's parameters; raises ValueError/ConfigError with a sentence."""
    participant = str(_param("participant", ""))
    group = Group.parse(_param("group", settings.group))
    lang = str(_param("lang", settings.lang))
    if lang not in ("de", "en"):
        raise ValueError(f"~lang must be de or en, got {lang!r}")
    n_trials = int(_param("n_trials", settings.n_trials))
    if n_trials < 1:
        raise ValueError(f"~n_trials must be at least 1, got {n_trials}")
    seed = int(_param("seed", -1 if settings.seed is None else settings.seed))
    jdir = _param("journal_dir", "") or str(settings.journal_root())
    learner_kind = _param("learner", "real")
    if learner_kind == "fake":
        from jaco_teach.study.fakes import FakeLearnerFactory
        learners = FakeLearnerFactory()
        speed_lo, speed_hi = 0.5, 2.0
    else:
        from jaco_teach.learning.settings import load_learner_config
        from jaco_teach.study.ports import RealLearnerFactory
        path = str(_param("learner_config", "") or "")
        learners = RealLearnerFactory(load_learner_config(path) if path else None)
        speed_lo, speed_hi = learners.cfg.speed.min, learners.cfg.speed.max
    judge = None
    if _param("judge", settings.judge) == "sim":
        from jaco_teach.study.judge import MinigolfJudge
        judge = MinigolfJudge()
    arm, owner, driver, clock = build_arm(_param("arm", settings.arm), settings)
    cfg = SessionConfig(participant=participant, group=group, n_trials=n_trials, lang=lang,
                        seed=None if seed < 0 else seed, speed_min=speed_lo, speed_max=speed_hi,
                        arm_recovery_timeout=float(_param("arm_recovery_timeout", settings.arm_recovery_timeout)),
                        submit_waits_for_marks=submit_waits(str(_param("submit_waits_for_marks",
                                                                       settings.submit_waits_for_marks)).lower(),
                                                            judge is not None),
                        snapshot_every=settings.snapshot_every, snapshot_growth=settings.snapshot_growth,
                        extra={"arm": _param("arm", settings.arm), "judge": judge is not None,
                               "learner": learner_kind})
    journal = Journal(journal_path(jdir, participant), clock=clock)
    session = Session(cfg, learners, arm, journal, judge=judge, clock=clock, log=_log)
    session.arm_owner = owner
    if driver is not None:
        session.joint_state_pub = publish_joint_states(driver)
    return session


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
        from jaco_teach.nodes.ros_clock import stamp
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
    try:
        settings = load_study_settings()
        session = build_session(settings)
    except Exception as exc:
        rospy.logfatal(f"teach: cannot start: {exc}")
        return 1
    node = TeachNode(session, bool(_param("export_on_finish", settings.export_on_finish)))
    from jaco_teach.nodes.lab_link import TeachLink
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
    session.close()
    owner = getattr(session, "arm_owner", None)
    if owner is not None:
        owner.close()
    del node
    return 0


if __name__ == "__main__":
    sys.exit(main())
