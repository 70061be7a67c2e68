"""The Jaco2 arm model: URDF parsing and a typed wrapper over the compiled KDL/Eigen extension.

``urdf/j2n6s300.urdf`` is the one source of the arm's kinematics, limits and inertials; this module
reads it (no xacro, no kdl_parser needed) into a :class:`ChainSpec` and hands that to
``jaco_teach.kinova_kdl_ext.ArmModel``. The fake arm builds its plant from the same spec with link
masses scaled (:meth:`ChainSpec.scaled_masses`), so the driver's compensation is tested against a
model that is not its own.

Conventions: joint angles are Kinova's raw angles in radians (the URDF's convention, no offset);
positions in metres; every pose in the base frame ``j2n6s300_link_base``; torques in N m.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path
from typing import Sequence

import numpy as np

from jaco_teach.config import package_path

BASE_LINK = "j2n6s300_link_base"
TIP_LINK = "j2n6s300_end_effector"


class ModelError(ValueError):
    """The URDF cannot be turned into an arm chain (missing links, malformed numbers...)."""


@dataclass(frozen=True)
class SegmentSpec:
    """One URDF joint with the link it carries.

    ``xyz`` (m) and ``rpy`` (rad) give the joint origin in the parent link frame; ``axis`` is in the
    joint frame; ``com`` (m) and ``inertia`` (ixx, ixy, ixz, iyy, iyz, izz in kg m^2, about the
    COM) are in the child link frame. ``velocity`` (rad/s) and ``effort`` (N m) are the URDF limits.
    """

    link: str
    joint: str
    movable: bool
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    mass: float = 0.0
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[float, float, float, float, float, float] = (0.0,) * 6
    limited: bool = False
    lower: float = -math.inf
    upper: float = math.inf
    velocity: float = math.inf
    effort: float = math.inf

    def as_ext_dict(self) -> dict:
        """The dict form the extension's constructor takes."""
        return {
            "link": self.link, "joint": self.joint, "movable": self.movable,
            "xyz": list(self.xyz), "rpy": list(self.rpy), "axis": list(self.axis),
            "mass": self.mass, "com": list(self.com), "inertia": list(self.inertia),
            "limited": self.limited, "lower": self.lower if self.limited else 0.0,
            "upper": self.upper if self.limited else 0.0,
        }


@dataclass(frozen=True)
class ChainSpec:
    """The chain from the base link to the end effector, as parsed from a URDF.

    ``base_segment`` is the base link itself (its mass does not move and is kept for completeness).
    """

    segments: tuple[SegmentSpec, ...]
    source: str = ""
    base_link: str = BASE_LINK
    tip_link: str = TIP_LINK
    extra: dict = field(default_factory=dict, compare=False)

    @property
    def movable(self) -> list[SegmentSpec]:
        """The segments whose joints move, in chain order (length 6 for the Jaco2)."""
        return [s for s in self.segments if s.movable]

    def inertia_for_masses(self, tensor_masses: Sequence[float | None]) -> "ChainSpec":
        """A copy whose movable links' inertia tensors are rescaled to their declared masses.

        ``tensor_masses`` (kg, one per movable joint, None = the declared mass): the mass each tensor
        of the URDF was computed with. kinova-ros computes the wrist and hand tensors with 0.1785 and
        0.727 kg while declaring 0.426367 and 0.99 kg; a rigid body's tensor scales with its mass, so
        the physically consistent tensor is the URDF's times declared / used.
        """
        masses = list(tensor_masses)
        if len(masses) != len(self.movable):
            raise ModelError(f"tensor_masses: expected {len(self.movable)} entries, got {len(masses)}")
        it = iter(masses)
        segs = []
        for s in self.segments:
            if s.movable:
                m = next(it)
                if m is not None:
                    if not (math.isfinite(m) and m > 0):
                        raise ModelError(f"tensor_masses: {s.name}: must be a positive mass in kg, got {m!r}")
                    s = replace(s, inertia=tuple(x * s.mass / m for x in s.inertia))
            segs.append(s)
        return replace(self, segments=tuple(segs))

    def scaled_masses(self, scales: Sequence[float]) -> "ChainSpec":
        """A copy whose movable links' masses are multiplied by ``scales`` (one per movable joint).

        Inertia tensors scale with the mass; centres of mass stay. Used to build a fake-arm plant
        that differs from the driver's model as a real arm does.
        """
        scales = [float(s) for s in scales]
        if len(scales) != len(self.movable):
            raise ModelError(f"scales: expected {len(self.movable)} factors, got {len(scales)}")
        if not all(math.isfinite(s) and s > 0 for s in scales):
            raise ModelError(f"scales: every factor must be finite and > 0, got {scales}")
        it = iter(scales)
        segs = []
        for s in self.segments:
            if s.movable:
                f = next(it)
                s = replace(s, mass=s.mass * f, inertia=tuple(x * f for x in s.inertia))
            segs.append(s)
        return replace(self, segments=tuple(segs))


def default_urdf_path() -> Path:
    """The shipped ``urdf/j2n6s300.urdf``."""
    return package_path("urdf", "j2n6s300.urdf")


def _floats(text: str | None, n: int, what: str, default: Sequence[float] | None = None) -> tuple:
    if text is None:
        if default is None:
            raise ModelError(f"{what}: missing")
        return tuple(float(x) for x in default)
    try:
        vals = tuple(float(x) for x in text.split())
    except ValueError as exc:
        raise ModelError(f"{what}: not numbers: {text!r}") from exc
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise ModelError(f"{what}: expected {n} finite numbers, got {text!r}")
    return vals


def urdf_moving_joints(path: str | Path | None = None) -> list[str]:
    """Names of every joint of the URDF (default: the shipped one) that is not fixed, in file order:
    the six arm joints and the fingers (what /joint_states must name for robot_state_publisher)."""
    p = Path(path) if path is not None else default_urdf_path()
    try:
        root = ET.parse(p).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ModelError(f"{p}: cannot read URDF: {exc}") from exc
    return [j.get("name") for j in root.findall("joint") if j.get("type") != "fixed"]


def load_urdf_spec(path: str | Path | None = None, base_link: str = BASE_LINK,
                   tip_link: str = TIP_LINK) -> ChainSpec:
    """Parse the chain ``base_link`` -> ``tip_link`` from a URDF file (default: the shipped one).

    Raises :class:`ModelError` naming the joint or link when the file does not describe a chain.
    """
    p = Path(path) if path is not None else default_urdf_path()
    try:
        root = ET.parse(p).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ModelError(f"{p}: cannot read URDF: {exc}") from exc
    links = {l.get("name"): l for l in root.findall("link")}
    by_child = {}
    for j in root.findall("joint"):
        child = j.find("child")
        if child is not None:
            by_child[child.get("link")] = j
    if base_link not in links or tip_link not in links:
        raise ModelError(f"{p}: links {base_link!r} and {tip_link!r} must both exist")
    chain = []
    name = tip_link
    while name != base_link:
        j = by_child.get(name)
        if j is None:
            raise ModelError(f"{p}: link {name!r} has no parent joint on the way to {base_link!r}")
        chain.append(j)
        name = j.find("parent").get("link")
    chain.reverse()
    segs = []
    for j in chain:
        jname = j.get("name")
        jtype = j.get("type")
        if jtype not in ("fixed", "revolute", "continuous"):
            raise ModelError(f"{p}: joint {jname!r} has unsupported type {jtype!r}")
        origin = j.find("origin")
        xyz = _floats(origin.get("xyz") if origin is not None else None, 3, f"{jname} origin xyz", (0, 0, 0))
        rpy = _floats(origin.get("rpy") if origin is not None else None, 3, f"{jname} origin rpy", (0, 0, 0))
        axis_el = j.find("axis")
        axis = _floats(axis_el.get("xyz") if axis_el is not None else None, 3, f"{jname} axis", (1, 0, 0))
        limit = j.find("limit")
        limited = jtype == "revolute"
        lower, upper, vel, eff = -math.inf, math.inf, math.inf, math.inf
        if limit is not None:
            if limited:
                lower = float(limit.get("lower", "nan"))
                upper = float(limit.get("upper", "nan"))
                if not (math.isfinite(lower) and math.isfinite(upper) and lower < upper):
                    raise ModelError(f"{p}: joint {jname!r} needs finite lower < upper limits")
            vel = float(limit.get("velocity", "inf"))
            eff = float(limit.get("effort", "inf"))
        elif limited:
            raise ModelError(f"{p}: revolute joint {jname!r} has no <limit>")
        child = j.find("child").get("link")
        mass, com, inertia = 0.0, (0.0, 0.0, 0.0), (0.0,) * 6
        inertial = links[child].find("inertial")
        if inertial is not None:
            m_el = inertial.find("mass")
            mass = float(m_el.get("value")) if m_el is not None else 0.0
            o = inertial.find("origin")
            com = _floats(o.get("xyz") if o is not None else None, 3, f"{child} inertial origin", (0, 0, 0))
            if o is not None and any(abs(v) > 0 for v in _floats(o.get("rpy"), 3, f"{child} inertial rpy", (0, 0, 0))):
                raise ModelError(f"{p}: link {child!r}: rotated inertial frames are not supported")
            i_el = inertial.find("inertia")
            if i_el is not None:
                inertia = tuple(float(i_el.get(k, "0")) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
        segs.append(SegmentSpec(link=child, joint=jname, movable=jtype != "fixed", xyz=xyz, rpy=rpy,
                                axis=axis, mass=mass, com=com, inertia=inertia, limited=limited,
                                lower=lower, upper=upper, velocity=vel, effort=eff))
    return ChainSpec(segments=tuple(segs), source=str(p), base_link=base_link, tip_link=tip_link)


def _as_q(q, n: int, name: str = "q") -> np.ndarray:
    a = np.asarray(q, dtype=float)
    if a.shape != (n,):
        raise ValueError(f"{name}: expected shape ({n},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: contains NaN or infinity")
    return a


class ArmModel:
    """Kinematics and dynamics of the arm in :class:`ChainSpec` ``spec``, computed by the extension.

    Parameters
    ----------
    spec : ChainSpec
        The chain (default: the shipped URDF).
    payload : float
        Mass in kg held at the end-effector origin (counted in gravity, M and C).
    gravity : array, shape (3,)
        Gravity in the base frame, m/s^2.
    """

    def __init__(self, spec: ChainSpec | None = None, payload: float = 0.0,
                 gravity: Sequence[float] = (0.0, 0.0, -9.81)) -> None:
        from jaco_teach import kinova_kdl_ext as ext

        self.spec = spec if spec is not None else load_urdf_spec()
        self.payload = float(payload)
        self._ext = ext.ArmModel([s.as_ext_dict() for s in self.spec.segments], self.payload, list(gravity))
        mov = self.spec.movable
        self.n_joints: int = len(mov)
        self.joint_names: list[str] = [s.joint for s in mov]
        self.lower: np.ndarray = np.array([s.lower for s in mov])
        self.upper: np.ndarray = np.array([s.upper for s in mov])
        self.limited: np.ndarray = np.array([s.limited for s in mov])
        self.max_velocity: np.ndarray = np.array([s.velocity for s in mov])
        self.max_effort: np.ndarray = np.array([s.effort for s in mov])

    @classmethod
    @lru_cache(maxsize=1)
    def default(cls) -> "ArmModel":
        """The shared model of the shipped URDF with no payload (treat it as read-only)."""
        return cls()

    @property
    def ext(self):
        """The underlying ``kinova_kdl_ext.ArmModel`` (for hot loops that want no wrapper call)."""
        return self._ext

    def fk(self, q, link: str | None = None) -> np.ndarray:
        """Pose (4, 4) of the end effector, or of ``link``'s frame, for joints ``q`` (6,) rad."""
        return self._ext.fk(q) if link is None else self._ext.fk_link(q, link)

    def fk_batch(self, q) -> tuple[np.ndarray, np.ndarray]:
        """End-effector positions (N, 3) m and rotations (N, 3, 3) for joints ``q`` (N, 6) rad."""
        return self._ext.fk_batch(q)

    def point_batch(self, q, point) -> np.ndarray:
        """Base-frame positions (N, 3) m of ``point`` (3,) m fixed in the end-effector frame."""
        return self._ext.point_batch(q, point)

    def jacobian(self, q) -> np.ndarray:
        """Geometric Jacobian (6, 6) of the end effector, rows vx vy vz wx wy wz, base frame."""
        return self._ext.jacobian(q)

    def ik(self, target, seed, tol: float = 1e-5, timeout: float = 0.005,
           seed_rng: int = 0) -> tuple[np.ndarray, bool]:
        """Joints (6,) rad reaching pose ``target`` (4, 4) within ``tol`` (m and rad), and success.

        Starts at ``seed`` (6,) rad and restarts from seeded random configurations until solved or
        ``timeout`` seconds pass; the result respects the limits of joints 2 and 3.
        """
        r = self._ext.ik(target, seed, tol, timeout, seed_rng)
        return np.asarray(r.q), bool(r.ok)

    def gravity(self, q) -> np.ndarray:
        """Holding torques (6,) N m at joints ``q`` (6,) rad: what the motors must give to stay still."""
        return self._ext.gravity(q)

    def mass_matrix(self, q) -> np.ndarray:
        """Joint-space inertia (6, 6) kg m^2 at ``q`` (6,) rad."""
        return self._ext.mass_matrix(q)

    def coriolis(self, q, qd) -> np.ndarray:
        """Coriolis and centrifugal torques C(q, qd) qd (6,) N m."""
        return self._ext.coriolis(q, qd)

    def forward_dynamics(self, q, qd, tau) -> np.ndarray:
        """Accelerations (6,) rad/s^2 solving M(q) qdd + C(q, qd) qd + g(q) = tau (6,) N m."""
        return self._ext.forward_dynamics(q, qd, tau)

    def within_limits(self, q, margin: float = 0.0) -> bool:
        """True when every limited joint of ``q`` (6,) or (N, 6) rad lies ``margin`` rad inside its limits."""
        a = np.asarray(q, dtype=float)
        lo = np.where(self.limited, self.lower + margin, -np.inf)
        hi = np.where(self.limited, self.upper - margin, np.inf)
        return bool(np.all((a >= lo) & (a <= hi)))
