"""The report's figures: moved to :mod:`jaco_teach.analysis.figures` (PNG, PDF and SVG, n in every
legend, colour-blind-safe palettes, English or German labels)."""
from jaco_teach.analysis.figures import *  # noqa: F401,F403
from jaco_teach.analysis.figures import __all__  # noqa: F401
