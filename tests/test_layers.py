"""The layer order, walked from the imports (docs/architecture.md draws it).

Every import in src/jaco_teach counts, also the ones inside functions: a lazy import hides a dependency
from a reader, not from this test. A package may import its own modules and the packages below it, never
one beside or above it, so the packages form no cycle. rospy and the generated messages are imported only
by the ros layer and the nodes.
"""
from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path
from typing import Dict, Iterator, List, Set, Tuple

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PKG = SRC / "jaco_teach"

# layer -> the layers it may import (besides itself). "foundation" is config.py, clock.py, the package's
# __init__ and the compiled kernels; "robot" the arm model every part uses.
ALLOWED: Dict[str, Set[str]] = {
    "foundation": set(),
    "robot": {"foundation"},
    "learning": {"foundation", "robot"},
    "kinova": {"foundation", "robot"},
    "task": {"foundation", "robot", "learning"},
    "study": {"foundation", "robot", "learning", "kinova", "task"},
    "analysis": {"foundation", "robot", "learning", "kinova", "task", "study"},
    "gui": {"foundation", "robot", "learning", "kinova", "task", "study"},
    "ros": {"foundation", "robot", "learning", "kinova", "task", "study"},
    "nodes": {"foundation", "robot", "learning", "kinova", "task", "study", "analysis", "gui", "ros"},
}
ROS_LAYERS = {"ros", "nodes"}
# top-level names that mean "this module needs a ROS 1 runtime" (rosbags, the pure-Python bag library the
# journal export uses, is not one of them)
ROS_MODULES = {"rospy", "rosgraph", "rosgraph_msgs", "roslib", "roslaunch", "rosservice", "rosbag", "genpy",
               "std_msgs", "std_srvs", "sensor_msgs", "trajectory_msgs", "visualization_msgs", "geometry_msgs",
               "actionlib", "tf", "tf2_ros", "tf2_msgs"}


def layer_of(module: str) -> str:
    """The layer of ``jaco_teach[.x[.y]]``."""
    parts = module.split(".")
    if len(parts) == 1 or parts[1] in ("config", "clock", "kinova_kdl_ext"):
        return "foundation"
    if parts[1] in ("msg", "srv"):
        return "ros-messages"
    return parts[1]


def module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports(path: Path) -> Iterator[Tuple[int, str]]:
    """(line, absolute module) of every import in ``path``, at any depth."""
    mod = module_name(path)
    package = mod.split(".") if path.name == "__init__.py" else mod.split(".")[:-1]
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            yield node.lineno, target
            if node.module is None or node.level:  # "from . import x" may name a submodule
                for a in node.names:
                    yield node.lineno, f"{target}.{a.name}"


def all_edges() -> List[Tuple[str, int, str]]:
    out = []
    for path in sorted(PKG.rglob("*.py")):
        for line, target in imports(path):
            out.append((str(path.relative_to(SRC)), line, target))
    return out


EDGES = all_edges()


def test_every_module_is_in_a_known_layer():
    layers = {layer_of(module_name(p)) for p in PKG.rglob("*.py")}
    assert layers <= set(ALLOWED), f"modules in no layer: {sorted(layers - set(ALLOWED))} (add them to ALLOWED)"


def test_no_package_imports_one_beside_or_above_it():
    bad = []
    for where, line, target in EDGES:
        if not target.startswith("jaco_teach"):
            continue
        src, dst = layer_of(module_name(SRC / where)), layer_of(target)
        if dst == "ros-messages":
            continue  # checked below
        if dst != src and dst not in ALLOWED[src]:
            bad.append(f"{where}:{line}: {src} imports {target} ({dst})")
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)


def test_only_the_ros_layer_and_the_nodes_import_ros():
    bad = []
    for where, line, target in EDGES:
        src = layer_of(module_name(SRC / where))
        needs_ros = target.split(".")[0] in ROS_MODULES or layer_of(target) == "ros-messages" \
            if target.startswith("jaco_teach") else target.split(".")[0] in ROS_MODULES
        if needs_ros and src not in ROS_LAYERS:
            bad.append(f"{where}:{line}: {target}")
    assert not bad, "ROS imported outside jaco_teach.ros and jaco_teach.nodes:\n" + "\n".join(bad)


def test_the_packages_form_no_cycle():
    graph: Dict[str, Set[str]] = defaultdict(set)
    for where, _, target in EDGES:
        if target.startswith("jaco_teach."):
            src, dst = layer_of(module_name(SRC / where)), layer_of(target)
            if src != dst:
                graph[src].add(dst)
    seen: Dict[str, int] = {}

    def visit(n: str, stack: List[str]) -> None:
        seen[n] = 1
        for m in sorted(graph[n]):
            if seen.get(m) == 1:
                pytest.fail("package cycle: " + " -> ".join(stack + [n, m]))
            if m not in seen:
                visit(m, stack + [n])
        seen[n] = 2

    for n in sorted(graph):
        if n not in seen:
            visit(n, [])


def test_the_checker_sees_a_violation(tmp_path):
    """The walk finds a lazy, relative upward import (so the tests above can fail)."""
    pkg = tmp_path / "jaco_teach" / "learning"
    pkg.mkdir(parents=True)
    (tmp_path / "jaco_teach" / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    f = pkg / "x.py"
    f.write_text("def f():\n    from ..study import session\n    from ..task.settings import load\n")
    global SRC
    old = SRC
    SRC = tmp_path
    try:
        found = [t for _, t in imports(f)]
    finally:
        SRC = old
    assert "jaco_teach.study" in found and "jaco_teach.study.session" in found and "jaco_teach.task.settings" in found
    assert layer_of("jaco_teach.task.settings") not in ALLOWED["learning"]


def test_setup_py_installs_every_package():
    """catkin installs only the packages setup.py lists: a new folder missing there works in the devel
    space and breaks an installed workspace."""
    text = (SRC.parent / "setup.py").read_text()
    listed = set(ast.literal_eval(text[text.index("packages=") + len("packages="): text.index("]", text.index("packages=")) + 1]))
    found = {module_name(p) for p in PKG.rglob("__init__.py")}
    assert found == listed, f"in src but not in setup.py: {sorted(found - listed)}; listed but absent: {sorted(listed - found)}"
