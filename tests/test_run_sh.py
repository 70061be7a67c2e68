"""run.sh hands the command its own arguments untouched (catkin's setup.sh must not see them)."""
import subprocess

from jaco_teach.config import package_path


def test_run_sh_passes_flags_that_catkin_setup_would_take():
    out = subprocess.run([str(package_path("run.sh")), "/usr/bin/printf", "%s|", "--help", "--extend", "a b"],
                         capture_output=True, text=True, timeout=60, check=True)
    assert out.stdout == "--help|--extend|a b|"
    assert out.stderr == ""
