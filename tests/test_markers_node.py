"""The marker node's rostest suite (real roscore, teach node on the kinematic arm), run from pytest."""
import pytest

from rostest_support import rostest_available, run_rostest

pytestmark = pytest.mark.skipif(not rostest_available(), reason="needs rostest and the built package (./run.sh)")


def test_markers_node(tmp_path):
    run_rostest("markers.test", timeout=240, args={"journal_dir": str(tmp_path)})
