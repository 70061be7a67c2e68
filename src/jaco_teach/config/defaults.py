"""Paper values that layers which must not import each other all need before a configuration is read.

Only the speed-factor range so far: ``learner.yaml``'s ``speed.min``/``speed.max`` default to it
(:class:`jaco_teach.learning.settings.SpeedConfig`), and the session, its state message, the GUI's slider
and the simulated participant use it until a learner's configuration says otherwise. Written here once.
"""
from __future__ import annotations

SPEED_MIN = 0.5
"""Slowest accepted execution speed factor (1.0 = the movement as generated)."""
SPEED_MAX = 2.0
"""Fastest accepted execution speed factor."""
SPEED_RANGE = (SPEED_MIN, SPEED_MAX)
