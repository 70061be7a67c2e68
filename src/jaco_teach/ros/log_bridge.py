"""One bridge from Python ``logging`` to rosout: the core's records reach ROS with their level.

The ROS-free core (everything outside ``ros/`` and ``nodes/``) logs through module loggers under
``jaco_teach`` (``logging.getLogger(__name__)``). A node calls :func:`install` once, right after
``rospy.init_node``; from then on every record of the ``jaco_teach`` logger tree goes to the rospy log
function of its level (rospy.logdebug / loginfo / logwarn / logerr / logfatal), which writes it to
rosout, the node's log file and the screen as rospy does for the node's own lines.

No line twice: rospy's configuration gives the root logger a file handler, and rospy's own functions log
through the ``rosout`` logger, which propagates to the root as well. A ``jaco_teach`` record that also
propagated to the root would be written to the log file twice, so :func:`install` stops its propagation.
"""
from __future__ import annotations

import logging
from typing import Optional

import rospy

ROOT = "jaco_teach"
"""The logger whose tree the bridge forwards (every module logger of the package is below it)."""

_LEVELS = ((logging.CRITICAL, "logfatal"), (logging.ERROR, "logerr"), (logging.WARNING, "logwarn"),
           (logging.INFO, "loginfo"))


def rospy_function_name(levelno: int) -> str:
    """The name of the rospy log function for a record of level ``levelno``: a level between two
    standard ones goes with the lower (``WARNING + 5`` is a warning), anything below INFO is debug."""
    for lo, name in _LEVELS:
        if levelno >= lo:
            return name
    return "logdebug"


class RosoutHandler(logging.Handler):
    """A logging handler that hands each record, formatted, to the rospy log function of its level.

    The message reads ``<module>: <text>`` with the module below ``jaco_teach`` (``study.session:
    refused: ...``), since rosout's own source line would name this handler; a record with an exception
    carries the traceback below the text.
    """

    def __init__(self, level: int = logging.NOTSET) -> None:
        super().__init__(level)
        self.setFormatter(_ShortNameFormatter("%(short)s: %(message)s"))

    def emit(self, record: logging.LogRecord) -> None:
        try:
            text = self.format(record)
            # looked up at each call, so rospy's current functions (and a test's stand-ins) are used
            getattr(rospy, rospy_function_name(record.levelno))(text)
        except Exception:      # a broken record must not take down the caller's thread
            self.handleError(record)


class _ShortNameFormatter(logging.Formatter):
    def format(self, record: logging.LogRecord) -> str:
        name = record.name
        record.short = name[len(ROOT) + 1:] if name.startswith(ROOT + ".") else name
        return super().format(record)


def install(level: Optional[int] = None) -> RosoutHandler:
    """Forward the ``jaco_teach`` logger tree to rosout (once per process: a second call returns the
    handler already installed). ``level``: the lowest level forwarded; default the level of rospy's
    ``rosout`` logger, i.e. the node's ``log_level`` (INFO unless the node asked for DEBUG)."""
    logger = logging.getLogger(ROOT)
    for h in logger.handlers:
        if isinstance(h, RosoutHandler):
            return h
    if level is None:
        level = logging.getLogger("rosout").getEffectiveLevel()
    handler = RosoutHandler()
    logger.addHandler(handler)
    logger.setLevel(level)
    logger.propagate = False
    return handler


def uninstall() -> None:
    """Undo :func:`install` (tests): the handler goes, records propagate to the root again."""
    logger = logging.getLogger(ROOT)
    for h in [h for h in logger.handlers if isinstance(h, RosoutHandler)]:
        logger.removeHandler(h)
    logger.setLevel(logging.NOTSET)
    logger.propagate = True
