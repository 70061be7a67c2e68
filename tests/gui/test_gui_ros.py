"""The GUI over ROS against the real teach node (rostest suite tests/rostest/gui_ros.test)."""
from pathlib import Path

import pytest

from rostest_support import rostest_available, run_rostest

SUITE = Path(__file__).resolve().parents[1] / "rostest" / "gui_ros.test"


@pytest.mark.skipif(not rostest_available(), reason="needs rostest and the built package (./run.sh)")
def test_gui_over_ros(tmp_path):
    out = run_rostest(SUITE, timeout=240, args={"journal_dir": str(tmp_path)})
    assert "gui_ros" in out
