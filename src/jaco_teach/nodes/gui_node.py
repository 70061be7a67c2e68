"""ROS entry points of the participant window and the experimenter panel.

Both are clients of the teach node: its services and its latched ``state`` topic under ``~ns``
(default ``/teach``), through :class:`jaco_teach.ros.teach_client.RosTeachClient`. This module reads the
parameters into :class:`jaco_teach.gui.compose.GuiParams`, builds the ROS client and the heartbeat, and
hands the client to the ROS-free composition (``jaco_teach.gui.compose``).

Parameters (private; checked, a bad one stops the window with a sentence naming it):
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
from typing import Any, Callable, Optional

import rospy


def _param(name: str, default: Any) -> Any:
    return rospy.get_param(f"~{name}", default)


def _main(node: str, role: str, compose: Callable[[Any, Any], Any], argv: Optional[list]) -> int:
    rospy.init_node(node, argv=argv, disable_signals=True)
    from jaco_teach.ros.log_bridge import install
    install()
    from jaco_teach.gui.compose import GuiParams
    try:
        p = GuiParams.read(_param)
        from jaco_teach.ros.lab_link import start_heartbeat
        from jaco_teach.ros.teach_client import RosTeachClient
        client = RosTeachClient(p.ns, timeout=p.timeout)
        start_heartbeat(client.ns, role)     # the teach node pauses when it stops
        parts = compose(p, client)
        return parts.run(should_quit=rospy.is_shutdown)
    except Exception as exc:   # a sentence in the log, not a Qt abort
        rospy.logfatal(f"{node}: cannot start: {exc}")
        return 1
    finally:
        rospy.signal_shutdown("window closed")


def main_participant(argv: Optional[list] = None) -> int:
    """rosrun jaco_teach participant_gui _group:=2 _lang:=de"""
    from jaco_teach.gui.compose import compose_participant
    return _main("participant_gui", "participant", compose_participant, argv)


def main_experimenter(argv: Optional[list] = None) -> int:
    """rosrun jaco_teach experimenter_panel _lang:=de"""
    from jaco_teach.gui.compose import compose_experimenter
    return _main("experimenter_panel", "experimenter", compose_experimenter, argv)


if __name__ == "__main__":
    sys.exit(main_participant())
