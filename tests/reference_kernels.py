"""Independent NumPy / PyKDL references for every kernel of jaco_teach.kinova_kdl_ext.

The extension is held to these in tests (dmpbbo-style parity): a change to either side that breaks
agreement fails the suite. Nothing here calls the extension.
"""
from __future__ import annotations

import math

import numpy as np


# ----------------------------------------------------------------------------- ProMP kernels
def basis(z: np.ndarray, n_basis: int, sigma: float):
    """Normalised Gaussian basis (N, K) and its phase derivatives, by autograd-free algebra."""
    z = np.asarray(z, float)[:, None]
    c = np.linspace(0.0, 1.0, n_basis)[None, :] if n_basis > 1 else np.array([[0.5]])
    d = z - c
    b = np.exp(-0.5 * d**2 / sigma**2)
    db = -d / sigma**2 * b
    ddb = (d**2 / sigma**4 - 1.0 / sigma**2) * b
    s, ds, dds = b.sum(1, keepdims=True), db.sum(1, keepdims=True), ddb.sum(1, keepdims=True)
    phi = b / s
    dphi = db / s - b * ds / s**2
    ddphi = ddb / s - 2 * db * ds / s**2 - b * dds / s**2 + 2 * b * ds**2 / s**3
    return phi, dphi, ddphi


def promp_mean(w: np.ndarray, n_dof: int, n_steps: int, duration: float, sigma: float):
    k = w.size // n_dof
    z = np.linspace(0.0, 1.0, n_steps)
    phi, dphi, _ = basis(z, k, sigma)
    W = w.reshape(n_dof, k)
    return z * duration, phi @ W.T, dphi @ W.T / duration


def promp_sample(mean, chol, eps, n_dof, n_steps, duration, sigma):
    w = mean[None, :] + eps @ np.tril(chol).T
    pos, vel = [], []
    for wi in w:
        _, p, v = promp_mean(wi, n_dof, n_steps, duration, sigma)
        pos.append(p)
        vel.append(v)
    return w, np.array(pos), np.array(vel)


def promp_fit(t, pos, n_basis, sigma, ridge):
    z = (t - t[0]) / (t[-1] - t[0])
    phi, _, _ = basis(z, n_basis, sigma)
    wt = np.linalg.solve(phi.T @ phi + ridge * np.eye(n_basis), phi.T @ pos)
    return wt.T.reshape(-1)


# ----------------------------------------------------------------------------- exact-constant chain
# The j2n6s300 chain (shared/reference/jaco2.md) written with exact multiples of math.pi, independent of
# the URDF file and its parser: (origin xyz m, origin rpy rad, movable about z).
EXACT_CHAIN = (
    ((0.0, 0.0, 0.15675), (0.0, math.pi, 0.0), True),
    ((0.0, 0.0016, -0.11875), (-math.pi / 2, 0.0, math.pi), True),
    ((0.0, -0.41, 0.0), (0.0, math.pi, 0.0), True),
    ((0.0, 0.2073, -0.0114), (-math.pi / 2, 0.0, math.pi), True),
    ((0.0, -0.03703, -0.06414), (math.pi / 3, 0.0, math.pi), True),
    ((0.0, -0.03703, -0.06414), (math.pi / 3, 0.0, math.pi), True),
    ((0.0, 0.0, -0.16), (math.pi, 0.0, math.pi / 2), False),
)


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF origin rotation (3, 3): Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def chain_steps(chain=EXACT_CHAIN):
    """(xyz (3,), R (3, 3), movable) per segment, for :func:`fk_numpy` and :func:`fk_batch_numpy`."""
    return [(np.array(xyz, float), rpy_matrix(*rpy), movable) for xyz, rpy, movable in chain]


def steps_from_spec(spec):
    """The same steps from a parsed URDF (jaco_teach.robot.model.ChainSpec); z axes only."""
    out = []
    for s in spec.segments:
        if s.movable:
            assert tuple(s.axis) == (0.0, 0.0, 1.0), "reference supports z axes only"
        out.append((np.array(s.xyz, float), rpy_matrix(*s.rpy), s.movable))
    return out


EXACT_STEPS = chain_steps()


def fk_numpy(q: np.ndarray, steps=EXACT_STEPS) -> np.ndarray:
    """End-effector pose (4, 4) for joints q (6,) rad: T = prod(origin_i Rz(q_i)), scalar loop."""
    T = np.eye(4)
    j = 0
    for xyz, R, movable in steps:
        A = np.eye(4)
        A[:3, :3] = R
        A[:3, 3] = xyz
        T = T @ A
        if movable:
            c, s = math.cos(q[j]), math.sin(q[j])
            j += 1
            T = T @ np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    return T


def fk_batch_numpy(Q: np.ndarray, steps=EXACT_STEPS):
    """Vectorised FK over configurations: Q (N, 6) rad -> positions (N, 3) m, rotations (N, 3, 3).

    As one would write it in numpy: each fixed origin is one BLAS product over the whole stack, each
    joint rotation two column updates."""
    Q = np.asarray(Q, float)
    n = len(Q)
    R = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
    p = np.zeros((n, 3))
    cs, sn = np.cos(Q), np.sin(Q)
    j = 0
    for xyz, Rf, movable in steps:
        p += R.reshape(-1, 3).dot(xyz).reshape(n, 3)
        R = (R.reshape(-1, 3) @ Rf).reshape(n, 3, 3)
        if movable:
            c, s = cs[:, j, None], sn[:, j, None]
            j += 1
            c0, c1 = R[:, :, 0].copy(), R[:, :, 1].copy()
            R[:, :, 0] = c * c0 + s * c1
            R[:, :, 1] = c * c1 - s * c0
    return p, R


def pose_error(T: np.ndarray, target: np.ndarray) -> tuple[float, float]:
    """Largest position component (m) and largest rotation-vector component (rad) of the error from
    pose T (4, 4) to ``target`` (4, 4), both in the base frame (KDL::diff, TRAC-IK's measure)."""
    dp = float(np.abs(target[:3, 3] - T[:3, 3]).max())
    Rerr = target[:3, :3] @ T[:3, :3].T
    cos_a = max(-1.0, min(1.0, (np.trace(Rerr) - 1.0) / 2.0))
    ang = math.acos(cos_a)
    v = np.array([Rerr[2, 1] - Rerr[1, 2], Rerr[0, 2] - Rerr[2, 0], Rerr[1, 0] - Rerr[0, 1]])
    nv = np.linalg.norm(v)
    if ang < 1e-6 or nv == 0.0:
        rotvec = 0.5 * v            # small angles: sin(a) ~ a, the skew part is the rotation vector
    else:
        rotvec = v / nv * ang
    return dp, float(np.abs(rotvec).max())


# ----------------------------------------------------------------------------- Kinova DH model
# ----------------------------------------------------------------------------- timing kernel
def _first_crossing(coeffs, lo, g, a):
    # Smallest root >= lo (1 - 1e-9) of the quadratic after which |g| passes a, clamped to lo; else inf.
    c = np.asarray(coeffs, float)
    if c[0] == 0.0:
        roots = [] if c[1] == 0.0 else [-c[2] / c[1]]
    else:
        disc = c[1] ** 2 - 4.0 * c[0] * c[2]
        if disc < 0.0:
            roots = []
        else:
            q = -0.5 * (c[1] + math.copysign(math.sqrt(disc), c[1]))
            roots = [q / c[0], c[2] / q] if q != 0.0 else [0.0]
    for r in sorted(roots):
        if r >= lo * (1.0 - 1e-9) and abs(g(max(r, lo) * (1.0 + 1e-7))) > a:
            return max(r, lo)
    return math.inf


def rate_ceiling(t, q, qd, vmax, vseg, amax, s_max):
    """Reference of ``kinova_kdl_ext.rate_ceiling``: (rate (N-1,), cause (N-1,), joint (N-1,))."""
    t, q, qd = (np.asarray(x, float) for x in (t, q, qd))
    n, nj = q.shape
    d = np.diff(t)
    p = np.diff(q, axis=0) / d[:, None]
    shade = 1.0 - 1e-9
    with np.errstate(divide="ignore"):
        lim = np.where(np.abs(qd) > 0, vmax * shade / np.abs(qd), np.inf)
        seg = np.where(np.abs(p) > 0, vseg * shade / np.abs(p), np.inf)
    per_joint = np.minimum(np.minimum(lim[:-1], lim[1:]), seg)
    vel = per_joint.min(axis=1)
    rate = np.where(vel < s_max, vel, s_max)
    cause = np.where(vel < s_max, 1, 0)
    joint = np.where(vel < s_max, per_joint.argmin(axis=1), -1)
    if amax is None or n < 3:
        return rate, cause, joint
    A = np.asarray(amax, float) * shade
    for i in range(1, n - 1):
        dp = np.abs(p[i] - p[i - 1])
        with np.errstate(divide="ignore"):
            kc2 = np.where(dp > 0, A * 0.5 * (d[i] + d[i - 1]) / dp, np.inf)
        kc = math.sqrt(kc2.min())
        if rate[i - 1] > kc and rate[i] > kc:
            s = i - 1 if rate[i - 1] < rate[i] else i
            rate[s], cause[s], joint[s] = kc, 2, int(kc2.argmin())

    def bound(i, fixed, forward):
        # Largest value of the other rate of pair (i-1, i) that keeps every joint within A.
        best, bj = math.inf, -1
        Dp, Dn = d[i - 1], d[i]
        for j in range(nj):
            Pn, Pp = p[i, j], p[i - 1, j]
            for sg in (1.0, -1.0):
                if forward:
                    x = fixed
                    g = lambda s: 2 * x * s * (Pn * s - Pp * x) / (Dp * s + Dn * x)  # noqa: E731
                    co = (2 * x * Pn, -(2 * x * x * Pp + sg * A[j] * Dp), -sg * A[j] * Dn * x)
                else:
                    y = fixed
                    g = lambda s: 2 * s * y * (Pn * y - Pp * s) / (Dp * y + Dn * s)  # noqa: E731
                    co = (-2 * y * Pp, 2 * y * y * Pn - sg * A[j] * Dn, -sg * A[j] * Dp * y)
                r = _first_crossing(co, fixed, g, A[j])
                if r < best:
                    best, bj = r, j
        return best, bj

    for _ in range(100):
        changed = False
        for i in range(1, n - 1):
            if rate[i] > rate[i - 1]:
                b, j = bound(i, rate[i - 1], True)
                if rate[i] > b:
                    rate[i], cause[i], joint[i], changed = b, 2, j, True
        for i in range(n - 2, 0, -1):
            if rate[i - 1] > rate[i]:
                b, j = bound(i, rate[i], False)
                if rate[i - 1] > b:
                    rate[i - 1], cause[i - 1], joint[i - 1], changed = b, 2, j, True
        if not changed:
            break
    else:
        rate[:] = rate.min()
    return rate, cause, joint


def kinova_dh_fk(q: np.ndarray) -> np.ndarray:
    """End-effector pose of Kinova's own DH model of the j2n6s300 (kinova_arm_kinematics.cpp)."""
    D1, D2, D3, D4, D5, D6, e2 = 0.2755, 0.41, 0.2073, 0.0741, 0.0741, 0.160, 0.0098
    aa = math.radians(30.0)
    sa, s2a = math.sin(aa), math.sin(2 * aa)
    a = [0, D2, 0, 0, 0, 0]
    alpha = [math.pi / 2, math.pi, math.pi / 2, 2 * aa, 2 * aa, math.pi]
    d = [D1, 0, -e2, -(D3 + sa / s2a * D4), -(sa / s2a * (D4 + D5)), -(sa / s2a * D5 + D6)]
    sign = [-1, 1, 1, 1, 1, 1]
    offset = [0, -math.pi / 2, math.pi / 2, 0, -math.pi, math.pi / 2]
    T = np.eye(4)
    for i in range(6):
        th = sign[i] * q[i] + offset[i]
        ct, st, ca, sal = math.cos(th), math.sin(th), math.cos(alpha[i]), math.sin(alpha[i])
        A = np.array([[ct, -st * ca, st * sal, a[i] * ct],
                      [st, ct * ca, -ct * sal, a[i] * st],
                      [0, sal, ca, d[i]],
                      [0, 0, 0, 1.0]])
        T = T @ A
    return T


# ----------------------------------------------------------------------------- PyKDL chain
class PyKdlArm:
    """The same URDF chain built with PyKDL by a different construction (origin segment + RotZ).

    Keeps the chain alive beside its solvers: PyKDL solvers hold a reference, not a copy.
    """

    def __init__(self, spec) -> None:
        import PyKDL as kdl

        self.kdl = kdl
        self.chain = kdl.Chain()
        for s in spec.segments:
            origin = kdl.Frame(kdl.Rotation.RPY(*s.rpy), kdl.Vector(*s.xyz))
            ixx, ixy, ixz, iyy, iyz, izz = s.inertia
            inertia = kdl.RigidBodyInertia(s.mass, kdl.Vector(*s.com),
                                           kdl.RotationalInertia(ixx, iyy, izz, ixy, ixz, iyz))
            if s.movable:
                assert tuple(s.axis) == (0.0, 0.0, 1.0), "reference supports z axes only"
                self.chain.addSegment(kdl.Segment(s.link + "_origin", kdl.Joint(kdl.Joint.Fixed), origin))
                self.chain.addSegment(kdl.Segment(s.link, kdl.Joint(kdl.Joint.RotZ), kdl.Frame(), inertia))
            else:
                self.chain.addSegment(kdl.Segment(s.link, kdl.Joint(kdl.Joint.Fixed), origin, inertia))
        self.n = self.chain.getNrOfJoints()
        self.fk_solver = kdl.ChainFkSolverPos_recursive(self.chain)
        self.dyn = kdl.ChainDynParam(self.chain, kdl.Vector(0, 0, -9.81))

    def jnt(self, q):
        j = self.kdl.JntArray(self.n)
        for i, v in enumerate(q):
            j[i] = float(v)
        return j

    def fk(self, q) -> np.ndarray:
        f = self.kdl.Frame()
        self.fk_solver.JntToCart(self.jnt(q), f)
        T = np.eye(4)
        for r in range(3):
            for c in range(3):
                T[r, c] = f.M[r, c]
            T[r, 3] = f.p[r]
        return T

    def gravity(self, q) -> np.ndarray:
        g = self.kdl.JntArray(self.n)
        self.dyn.JntToGravity(self.jnt(q), g)
        return np.array([g[i] for i in range(self.n)])

    def mass_matrix(self, q) -> np.ndarray:
        m = self.kdl.JntSpaceInertiaMatrix(self.n)
        self.dyn.JntToMass(self.jnt(q), m)
        return np.array([[m[i, j] for j in range(self.n)] for i in range(self.n)])

    def coriolis(self, q, qd) -> np.ndarray:
        c = self.kdl.JntArray(self.n)
        self.dyn.JntToCoriolis(self.jnt(q), self.jnt(qd), c)
        return np.array([c[i] for i in range(self.n)])


def random_configs(model, n: int, seed: int) -> np.ndarray:
    """Configurations (n, 6) rad: continuous joints in [-pi, pi], joints 2 and 3 within their limits."""
    rng = np.random.default_rng(seed)
    lo = np.where(model.limited, model.lower, -np.pi)
    hi = np.where(model.limited, model.upper, np.pi)
    return rng.uniform(lo, hi, size=(n, model.n_joints))
