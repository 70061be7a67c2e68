"""rostest suites of the teach node (tests/rostest/teach_*.test), run from pytest.

The five-trial session runs on the fake arm twice: with driver and fake arm on a virtual bus inside the
teach node (arm sim), and through the driver node's services (arm driver); the others use the kinematic arm, since what they check (refusals, the
journal under load, resume after SIGKILL) does not depend on the arm and the fake arm runs in real time.
"""
from __future__ import annotations

import pytest

from rostest_support import rostest_available, run_rostest

pytestmark = pytest.mark.skipif(not rostest_available(), reason="needs rostest and the built package (./run.sh)")


@pytest.mark.parametrize("scenario, arm", [("session", "sim"), ("session", "driver"), ("bad_calls", "kinematic"),
                                           ("rapid", "kinematic"), ("resume", "kinematic")])
def test_teach_node(scenario, arm, tmp_path):
    run_rostest(f"teach_{scenario}.test", timeout=400, args={"journal_dir": str(tmp_path), "arm": arm})
