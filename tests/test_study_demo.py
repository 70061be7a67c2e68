"""scripts/demo end to end, short: its own master on a free loopback port, the sim stack, a simulated
Group 2 participant over the teach node's services, and the journal, bag and CSV it says it wrote."""
from __future__ import annotations

import csv
import re
import subprocess
import sys
from pathlib import Path

import pytest

from rostest_support import rostest_available

pytestmark = pytest.mark.skipif(not rostest_available(), reason="needs roslaunch and the built package (./run.sh)")

ROOT = Path(__file__).resolve().parents[1]


def test_demo_fast_three_trials(tmp_path):
    out = tmp_path / "demo"
    proc = subprocess.run([sys.executable, str(ROOT / "scripts" / "demo"), "--fast", "--trials", "3",
                           "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=180)
    assert proc.returncode == 0, proc.stdout[-4000:]
    lines = proc.stdout.splitlines()
    trials = [ln for ln in lines if re.match(r"trial +\d+/3 ", ln)]
    assert len(trials) == 3, proc.stdout
    assert "http://127.0.0.1:" in lines[0]
    for kind, suffix in (("journal", ".jsonl"), ("bag", ".bag"), ("csv", ".csv")):
        ln = next(ln for ln in lines if ln.startswith(kind + ":"))
        path = Path(ln.split()[1])
        assert path.suffix == suffix and path.is_file() and path.parent == out.resolve()
    rows = list(csv.DictReader(open(out / "DEMO01.csv")))
    assert [r["trial"] for r in rows] == ["1", "2", "3"]
    # the demo refuses to reuse a folder whose journal would be resumed
    again = subprocess.run([sys.executable, str(ROOT / "scripts" / "demo"), "--fast", "--trials", "3",
                            "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=60)
    assert again.returncode == 2 and "exists" in again.stdout
