"""Run a rostest suite from pytest, so that one pytest summary counts every test.

rostest starts its own master on a free port, so suites do not collide with a running roscore or
with each other. A failing suite fails the pytest test with rostest's own report attached.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

TESTS_DIR = Path(__file__).resolve().parent


def rostest_available() -> bool:
    """True when rostest can be run and the package is on ROS_PACKAGE_PATH (./run.sh sets that)."""
    return shutil.which("rostest") is not None and "ROS_PACKAGE_PATH" in os.environ


def run_rostest(test_file: str | os.PathLike, timeout: float = 180.0, args: dict | None = None) -> str:
    """Run ``tests/rostest/<test_file>`` (or an absolute path) and return rostest's output.

    ``args`` are passed as ``name:=value`` launch arguments. Raises AssertionError with the output
    when any test in the suite fails or errors, or when the suite does not finish in ``timeout`` s.
    """
    path = Path(test_file)
    if not path.is_absolute():
        path = TESTS_DIR / "rostest" / path
    if not path.is_file():
        raise FileNotFoundError(f"no rostest file {path}")
    results = tempfile.mkdtemp(prefix="rostest-results-")
    cmd = ["rostest", "--text", f"--results-base-dir={results}", str(path)]
    cmd += [f"{k}:={v}" for k, v in (args or {}).items()]
    env = dict(os.environ)
    env.setdefault("ROS_IP", "127.0.0.1")
    env["ROS_HOSTNAME"] = "127.0.0.1"
    env.setdefault("PYTHONUNBUFFERED", "1")
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=timeout, env=env)
    except subprocess.TimeoutExpired as exc:
        out = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        raise AssertionError(f"rostest {path.name} did not finish within {timeout} s\n{out[-6000:]}") from exc
    finally:
        shutil.rmtree(results, ignore_errors=True)
    out = proc.stdout
    ok = proc.returncode == 0 and "RESULT: SUCCESS" in out
    if not ok:
        raise AssertionError(f"rostest {path.name} failed (exit {proc.returncode}):\n{out[-8000:]}")
    return out
