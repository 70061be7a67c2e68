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
