"""Angle units, defined once. Everything inside the package is in radians; degrees appear only at the
edges: the arm's wire format (protocol.py), YAML keys that say ``_deg``, and messages for people."""
import math

D2R = math.pi / 180.0  # radians per degree
R2D = 180.0 / math.pi  # degrees per radian
