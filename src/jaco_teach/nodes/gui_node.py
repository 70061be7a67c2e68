"""ROS entry points of the participant window and the experimenter panel.

Both are clients of the teach node: its services and its latched ``state`` topic under ``~ns``
(default ``/teach``), through :class:`jaco_teach.ros.teach_client.RosTeachClient`. This module only
reads parameters, starts rospy and hands the client to the ROS-free GUI (``jaco_teach.gui.app``).

Parameters (private):
  ~ns       teach node namespace (default /teach)
  ~group    1 | 2 for the participant window; 0 or unset = take it from the session state
  ~lang     de | en (default de, as in the study)
  ~timeout  seconds a service call may wait for the teach node (default 10)
  ~state_timeout  seconds the participant window waits for the first state when ~group is unset
  ~screen   number of the screen to open on (0, 1, ...; -1 = the primary)
  ~fullscreen  true: full screen on that screen (the participant window as a kiosk)
"""
from __future__ import annotations

import sys
from typing import Any, Optional

import rospy


def _param(name: str, default: Any) -> Any:
    return rospy.get_param(f"~{name}", default)


def _client():
    from jaco_teach.ros.teach_client import RosTeachClient
    return RosTeachClient(str(_param("ns", "/teach")), timeout=float(_param("timeout", 10.0)))


def _lang() -> str:
    lang = str(_param("lang", "de"))
    if lang not in ("de", "en"):
        raise ValueError(f"~lang must be de or en, got {lang!r}")
    return lang


def _group() -> Optional[int]:
    g = _param("group", 0)
    if g in (0, "0", "", None):
        return None
    if str(g) not in ("1", "2"):
        raise ValueError(f"~group must be 1 or 2 (or 0 = from the session), got {g!r}")
    return int(g)


def _screen() -> Optional[int]:
    v = int(_param("screen", -1))
    return None if v < 0 else v


def _fullscreen() -> bool:
    v = _param("fullscreen", False)
    return v is True or str(v).lower() in ("true", "1")


def main_participant(argv: Optional[list] = None) -> int:
    """rosrun jaco_teach participant_gui _group:=2 _lang:=de"""
    rospy.init_node("participant_gui", argv=argv, disable_signals=True)
    from jaco_teach.gui.app import run_participant
    try:
        lang, group = _lang(), _group()
        client = _client()
        from jaco_teach.ros.lab_link import start_heartbeat
        start_heartbeat(client.ns, "participant")     # the teach node pauses when it stops
        return run_participant(client, group, lang, should_quit=rospy.is_shutdown,
                               state_timeout=float(_param("state_timeout", 30.0)), screen=_screen(),
                               fullscreen=_fullscreen())
    except Exception as exc:   # a sentence in the log, not a Qt abort
        rospy.logfatal(f"participant_gui: cannot start: {exc}")
        return 1
    finally:
        rospy.signal_shutdown("window closed")


def main_experimenter(argv: Optional[list] = None) -> int:
    """rosrun jaco_teach experimenter_panel _lang:=de"""
    rospy.init_node("experimenter_panel", argv=argv, disable_signals=True)
    from jaco_teach.gui.app import run_experimenter
    try:
        client = _client()
        from jaco_teach.ros.lab_link import start_heartbeat
        start_heartbeat(client.ns, "experimenter")
        return run_experimenter(client, _lang(), should_quit=rospy.is_shutdown, screen=_screen(),
                                fullscreen=_fullscreen())
    except Exception as exc:
        rospy.logfatal(f"experimenter_panel: cannot start: {exc}")
        return 1
    finally:
        rospy.signal_shutdown("window closed")


if __name__ == "__main__":
    sys.exit(main_participant())
