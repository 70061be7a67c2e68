"""Shared pytest set-up: headless Qt, loopback-only ROS, and the tests folder on sys.path."""
import os
import sys
from pathlib import Path

# Qt aborts without a display; every GUI test runs offscreen.
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
# Anything a test starts stays on this machine.
os.environ.setdefault("ROS_IP", "127.0.0.1")
os.environ.setdefault("ROS_HOSTNAME", "127.0.0.1")
os.environ.setdefault("MPLBACKEND", "Agg")

sys.path.insert(0, str(Path(__file__).resolve().parent))

# Property tests draw their examples from a fixed seed: the suite's verdict is the same on every run and
# every machine (a failure found once is found again). Explore new examples with
# HYPOTHESIS_PROFILE=explore.
try:
    from hypothesis import settings as _hyp_settings

    _hyp_settings.register_profile("jaco_teach", derandomize=True, print_blob=True)
    _hyp_settings.register_profile("explore", derandomize=False, print_blob=True)
    _hyp_settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "jaco_teach"))
except ImportError:  # hypothesis is in requirements.txt; a bare interpreter still collects the rest
    pass
