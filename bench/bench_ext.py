"""Extension kernels against their peers, like for like (issues 2 and 20).

Every comparison gives each implementation the same basis and the same inputs, checks that their
outputs agree before anything is timed, and times them in alternation in the same run
(timing.side_by_side), so a change of load on the shared machine hits all of them alike. Rows:

- ProMP at the learner's own size (config/learner.yaml: K = 10, N = 151) against numpy with the
  basis cached, in the fastest forms found (one stacked product for positions and velocities);
- ProMP at K = 20, N = 1000 against movement_primitives with its own basis width, and the
  least-squares fit against its `weights` (its `imitate` is an EM fit of mean and covariance);
- batch FK against a vectorised numpy FK and a PyKDL loop, both returning positions and rotations;
- IK on TRAC-IK's protocol (10,000 poses, 1e-5, mid seed, 5 ms) and from far seeds (>= 3 rad, 1 ms),
  every answer of every solver checked with the exact-constant reference FK.
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from timing import fmt, load_average, side_by_side, table

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import reference_kernels as ref  # noqa: E402

from jaco_teach import kinova_kdl_ext as ext  # noqa: E402
from jaco_teach.robot.model import ArmModel, default_urdf_path, load_urdf_spec  # noqa: E402

D = 6
PEER_K, PEER_N, DURATION = 20, 1000, 3.0
IK_POSES, IK_TOL = 10000, 1e-5


def _ratio(slow: float, fast: float) -> str:
    return f"{slow / fast:.2f}x"


def _agree(name: str, got, want, atol: float) -> float:
    """Largest absolute difference; raises before any timing when it exceeds atol."""
    err = float(np.max(np.abs(np.asarray(got) - np.asarray(want))))
    if not err <= atol:
        raise AssertionError(f"{name}: outputs differ by {err:.3g} (> {atol:g}); not timed")
    return err


def bench_promp_learner(results: dict, rows: list) -> None:
    from jaco_teach.task.learner_factory import default_parts

    parts = default_parts()
    model, cfg = parts.model, parts.model.cfg
    k, n, dur, sigma = cfg.n_basis, cfg.n_steps, cfg.duration, cfg.basis_width
    rng = np.random.default_rng(0)
    w = np.array(parts.initial_mean)
    chol = model.base_chol(cfg.initial_std)
    e1, e2 = rng.standard_normal((1, D * k)), rng.standard_normal((2, D * k))
    kernel = ext.Promp(D, k, n, dur, sigma)
    phi, dphi, _ = ref.basis(np.linspace(0.0, 1.0, n), k, sigma)
    phi_t = np.ascontiguousarray(phi.T)
    both_t = np.ascontiguousarray(np.vstack([phi, dphi / dur]).T)  # (K, 2N): one product for q and qd
    chol_t = np.ascontiguousarray(chol.T)
    W = w.reshape(D, k)

    def np_pos():
        return (W @ phi_t).T

    def np_posvel():
        y = W @ both_t
        return y[:, :n].T, y[:, n:].T

    def np_sample(eps):
        ws = w + eps @ chol_t
        y = ws.reshape(-1, D, k) @ both_t
        return ws, y[:, :, :n].transpose(0, 2, 1), y[:, :, n:].transpose(0, 2, 1)

    _, q_ref, qd_ref = ref.promp_mean(w, D, n, dur, sigma)
    errs = [_agree("positions", kernel.mean(w, False)[0], q_ref, 1e-12), _agree("positions", np_pos(), q_ref, 1e-12),
            _agree("velocities", kernel.mean(w)[1], qd_ref, 1e-12), _agree("velocities", np_posvel()[1], qd_ref, 1e-12),
            _agree("model", model.trajectory(w)[2], qd_ref, 1e-12)]
    for eps in (e1, e2):
        w_r, q_r, qd_r = ref.promp_sample(w, chol, eps, D, n, dur, sigma)
        for got in (kernel.sample(w, chol, eps), np_sample(eps)):
            errs += [_agree("sample w", got[0], w_r, 1e-12), _agree("sample q", got[1], q_r, 1e-12),
                     _agree("sample qd", got[2], qd_r, 1e-12)]
    load0 = load_average()
    t = side_by_side({
        "ext_pos": lambda: kernel.mean(w, False), "numpy_pos": np_pos,
        "ext_posvel": lambda: kernel.mean(w), "numpy_posvel": np_posvel,
        "model_trajectory": lambda: model.trajectory(w),
        "ext_sample": lambda: kernel.sample(w, chol, e1), "numpy_sample": lambda: np_sample(e1),
        "ext_pair": lambda: kernel.sample(w, chol, e2), "numpy_pair": lambda: np_sample(e2),
        "model_pair": lambda: model.sample(w, chol, e2)})
    size = f"D={D} K={k} N={n}"
    rows += [
        (f"ProMP mean {size}, positions", "extension (Promp)", fmt(t["ext_pos"]), ""),
        ("", "numpy, cached basis", fmt(t["numpy_pos"]), _ratio(t["numpy_pos"], t["ext_pos"])),
        ("ProMP mean, positions + velocities", "extension (Promp)", fmt(t["ext_posvel"]), ""),
        ("", "numpy, cached basis, one product", fmt(t["numpy_posvel"]), _ratio(t["numpy_posvel"], t["ext_posvel"])),
        ("", "MovementModel.trajectory", fmt(t["model_trajectory"]), ""),
        ("One sample, w and q, qd", "extension (Promp)", fmt(t["ext_sample"]), ""),
        ("", "numpy, cached basis", fmt(t["numpy_sample"]), _ratio(t["numpy_sample"], t["ext_sample"])),
        ("A pair of samples, w and q, qd", "extension (Promp)", fmt(t["ext_pair"]), ""),
        ("", "numpy, cached basis", fmt(t["numpy_pair"]), _ratio(t["numpy_pair"], t["ext_pair"])),
        ("", "MovementModel.sample", fmt(t["model_pair"]), ""),
    ]
    results["promp_learner_size"] = {
        "size": {"n_dof": D, "n_basis": k, "n_steps": n, "sigma": sigma}, "seconds": t,
        "numpy_over_ext": {key: t[f"numpy_{key}"] / t[f"ext_{key}"] for key in ("pos", "posvel", "sample", "pair")},
        "max_output_difference": max(errs), "load_before": load0, "load_after": load_average(),
        "simd_level": ext.simd_level()}


def bench_promp_peer(results: dict, rows: list) -> None:
    from movement_primitives.promp import ProMP

    k, n = PEER_K, PEER_N
    # movement_primitives' own basis: variance h = -1 / (8 K^2 ln 0.7) in phase units.
    sigma = math.sqrt(-1.0 / (8.0 * k * k * math.log(0.7)))
    rng = np.random.default_rng(1)
    w = rng.normal(size=D * k)
    cov = np.diag(rng.uniform(0.01, 0.1, D * k))
    chol = np.linalg.cholesky(cov)
    t = np.linspace(0.0, DURATION, n)
    mp = ProMP(n_dims=D, n_weights_per_dim=k)
    mp.from_weight_distribution(w, cov)
    kernel = ext.Promp(D, k, n, DURATION, sigma)
    # movement_primitives normalises the times it is given in place: each call gets its own copy.
    errs = [_agree("mean positions", kernel.mean(w, False)[0], mp.mean_trajectory(t.copy()), 1e-10),
            _agree("mean velocities", kernel.mean(w)[1], mp.mean_velocities(t.copy()) / DURATION, 1e-9)]
    eps = rng.standard_normal((2, D * k))
    ws, qs, _ = kernel.sample(w, chol, eps, with_velocity=False)
    errs += [_agree("sampled trajectories", qs[i], mp.trajectory_from_weights(t.copy(), ws[i]), 1e-10)
             for i in range(2)]
    demo = kernel.mean(w, False)[0]
    fit = ext.promp_fit(t, demo, k, sigma, 1e-12)
    errs.append(_agree("fitted weights", fit, mp.weights(t.copy(), demo, lmbda=1e-12), 1e-7))
    mp_rng = np.random.RandomState(0)
    draw = np.random.default_rng(2)

    def ext_pair():
        # movement_primitives draws its weights inside; the extension's draw is timed too.
        return kernel.sample(w, chol, draw.standard_normal((2, D * k)), with_velocity=False)

    load0 = load_average()
    tm = side_by_side({"ext_pos": lambda: kernel.mean(w, False), "mp_pos": lambda: mp.mean_trajectory(t.copy()),
                       "ext_posvel": lambda: kernel.mean(w),
                       "mp_posvel": lambda: (mp.mean_trajectory(t.copy()), mp.mean_velocities(t.copy())),
                       "ext_pair": ext_pair,
                       "mp_pair": lambda: mp.sample_trajectories(t.copy(), 2, mp_rng),
                       "ext_fit": lambda: ext.promp_fit(t, demo, k, sigma, 1e-12),
                       "mp_fit": lambda: mp.weights(t.copy(), demo, lmbda=1e-12)}, repeat=5, budget=0.1)
    size = f"D={D} K={k} N={n}, sigma={sigma:.4f}"
    rows += [
        (f"ProMP mean {size}, positions", "extension (Promp)", fmt(tm["ext_pos"]), ""),
        ("", "movement_primitives 0.9.1", fmt(tm["mp_pos"]), _ratio(tm["mp_pos"], tm["ext_pos"])),
        ("ProMP mean, positions + velocities", "extension (Promp)", fmt(tm["ext_posvel"]), ""),
        ("", "movement_primitives 0.9.1", fmt(tm["mp_posvel"]), _ratio(tm["mp_posvel"], tm["ext_posvel"])),
        ("Draw and evaluate a pair, positions", "extension (Promp)", fmt(tm["ext_pair"]), ""),
        ("", "movement_primitives 0.9.1", fmt(tm["mp_pair"]), _ratio(tm["mp_pair"], tm["ext_pair"])),
        ("Least-squares fit of a recording", "extension promp_fit", fmt(tm["ext_fit"]), ""),
        ("", "movement_primitives weights", fmt(tm["mp_fit"]), _ratio(tm["mp_fit"], tm["ext_fit"])),
    ]
    results["promp_peer"] = {"size": {"n_dof": D, "n_basis": k, "n_steps": n, "sigma": sigma}, "seconds": tm,
                             "max_output_difference": max(errs), "load_before": load0, "load_after": load_average()}


def bench_fk(results: dict, rows: list, model: ArmModel, kdl_arm) -> None:
    import PyKDL as kdl

    steps = ref.steps_from_spec(model.spec)
    j, f, solver = kdl.JntArray(6), kdl.Frame(), kdl_arm.fk_solver

    def pykdl_loop(Q):
        pos, rot = np.empty((len(Q), 3)), np.empty((len(Q), 9))
        for i, q in enumerate(Q.tolist()):
            for c in range(6):
                j[c] = q[c]
            solver.JntToCart(j, f)
            p, m = f.p, f.M
            pos[i] = (p[0], p[1], p[2])
            rot[i] = (m[0, 0], m[0, 1], m[0, 2], m[1, 0], m[1, 1], m[1, 2], m[2, 0], m[2, 1], m[2, 2])
        return pos, rot.reshape(-1, 3, 3)

    out = {}
    for n in (1000, 100000):
        Q = ref.random_configs(model, n, seed=1)
        pe, re = model.fk_batch(Q)
        pn, rn = ref.fk_batch_numpy(Q, steps)
        errs = [_agree("fk positions", pe, pn, 1e-12), _agree("fk rotations", re, rn, 1e-12)]
        fns = {"ext": lambda: model.fk_batch(Q), "numpy": lambda: ref.fk_batch_numpy(Q, steps)}
        if n <= 1000:
            pk, rk = pykdl_loop(Q)
            errs += [_agree("PyKDL positions", pe, pk, 1e-12), _agree("PyKDL rotations", re, rk, 1e-12)]
            fns["pykdl"] = lambda: pykdl_loop(Q)
        load0 = load_average()
        tm = side_by_side(fns, repeat=7 if n <= 1000 else 3, budget=0.1)
        rows.append((f"Batch FK, {n} configurations (pos + rot)", "extension fk_batch", fmt(tm["ext"]),
                     f"{tm['ext'] / n * 1e9:.0f} ns each"))
        rows.append(("", "numpy, vectorised", fmt(tm["numpy"]), _ratio(tm["numpy"], tm["ext"])))
        if "pykdl" in tm:
            rows.append(("", "PyKDL loop", fmt(tm["pykdl"]), _ratio(tm["pykdl"], tm["ext"])))
        out[str(n)] = {"seconds": tm, "max_output_difference": max(errs), "load_before": load0,
                       "load_after": load_average()}
    results["fk_batch"] = out


def bench_gravity(results: dict, rows: list, model: ArmModel, kdl_arm) -> None:
    q = ref.random_configs(model, 1, seed=2)[0]
    _agree("gravity", model.gravity(q), kdl_arm.gravity(q), 1e-10)
    tm = side_by_side({"ext": lambda: model.gravity(q), "pykdl": lambda: kdl_arm.gravity(q)})
    rows += [("Gravity torques, one call", "extension", fmt(tm["ext"]), ""),
             ("", "PyKDL ChainDynParam", fmt(tm["pykdl"]), _ratio(tm["pykdl"], tm["ext"]))]
    results["gravity"] = {"ext_s": tm["ext"], "pykdl_s": tm["pykdl"]}


def _far_seeds(model: ArmModel, Q: np.ndarray, rng) -> np.ndarray:
    """A seed per configuration at least 3 rad from it (joint-space norm, turns of continuous joints
    folded), drawn uniformly within the limits (continuous joints in [-pi, pi])."""
    lo = np.where(model.limited, model.lower, -np.pi)
    hi = np.where(model.limited, model.upper, np.pi)
    seeds = np.empty_like(Q)
    for i, q in enumerate(Q):
        while True:
            s = rng.uniform(lo, hi)
            d = np.where(model.limited, s - q, np.remainder(s - q + np.pi, 2 * np.pi) - np.pi)
            if np.linalg.norm(d) >= 3.0:
                seeds[i] = s
                break
    return seeds


def bench_ik(results: dict, rows: list, model: ArmModel, kdl_arm) -> None:
    import PyKDL as kdl
    from trac_ik import TracIK

    Q = ref.random_configs(model, IK_POSES, seed=3)
    targets = [ref.fk_numpy(q) for q in Q]
    mid = np.array([0.0, math.pi, math.pi, 0.0, 0.0, 0.0])  # mid-range of every joint, as TRAC-IK's tests
    far = _far_seeds(model, Q, np.random.default_rng(4))

    def verified(q, T) -> bool:
        # One yardstick for every solver: the exact-constant reference FK, each position and
        # rotation-vector component within the tolerance, the limits kept.
        if q is None:
            return False
        q = np.asarray(q, float)
        dp, dr = ref.pose_error(ref.fk_numpy(q), T)
        return dp <= IK_TOL and dr <= IK_TOL and model.within_limits(q, margin=-1e-9)

    lo, hi, q_init, q_out = kdl.JntArray(6), kdl.JntArray(6), kdl.JntArray(6), kdl.JntArray(6)
    for c in range(6):
        lo[c] = model.lower[c] if model.limited[c] else -2 * math.pi
        hi[c] = model.upper[c] if model.limited[c] else 2 * math.pi
    # PyKDL solvers keep references to the solvers they are given: all three must stay alive.
    fk = kdl.ChainFkSolverPos_recursive(kdl_arm.chain)
    vel = kdl.ChainIkSolverVel_pinv(kdl_arm.chain)
    nr = kdl.ChainIkSolverPos_NR_JL(kdl_arm.chain, lo, hi, fk, vel, 100, IK_TOL)

    def kdl_solve(i, T, seed):
        for c in range(6):
            q_init[c] = seed[c]
        f = kdl.Frame(kdl.Rotation(*T[:3, :3].reshape(-1)), kdl.Vector(*T[:3, 3]))
        return None if nr.CartToJnt(q_init, f, q_out) < 0 else [q_out[c] for c in range(6)]

    out = {}
    for label, seeds, timeout in (("mid seed, 5 ms", [mid] * IK_POSES, 0.005), ("far seed, 1 ms", far, 0.001)):
        tracik = TracIK("j2n6s300_link_base", "j2n6s300_end_effector", str(default_urdf_path()), timeout, IK_TOL,
                        "Speed")
        solvers = (("extension (LM + restarts)",
                    lambda i, T, s: (lambda r: r.q if r.ok else None)(model.ext.ik(T, s, IK_TOL, timeout, i, 60))),
                   ("TRAC-IK (pytracik 0.0.3, Speed)", lambda i, T, s: tracik.ik(T[:3, 3], T[:3, :3], s)),
                   ("KDL NR_JL (PyKDL, maxiter 100)", kdl_solve))
        section = {"load_before": load_average()}
        for name, solve in solvers:
            ok, spent = 0, 0.0
            for i, (T, s) in enumerate(zip(targets, seeds)):
                t0 = time.perf_counter()
                q = solve(i, T, s)
                spent += time.perf_counter() - t0
                ok += verified(q, T)
            section[name] = {"success": ok / IK_POSES, "mean_s": spent / IK_POSES}
            rows.append((f"IK, {IK_POSES} poses, 1e-5, {label}" if name == solvers[0][0] else "", name,
                         f"{fmt(spent / IK_POSES)} mean", f"success {100 * ok / IK_POSES:.2f} %"))
        section["load_after"] = load_average()
        out[label] = section
    results["ik"] = out


def main(results: dict) -> None:
    model = ArmModel()
    kdl_arm = ref.PyKdlArm(load_urdf_spec())
    rows: list = []
    print(f"load average at start: {load_average():.2f} (2 cores, shared)")
    bench_promp_learner(results, rows)
    bench_promp_peer(results, rows)
    bench_fk(results, rows, model, kdl_arm)
    bench_gravity(results, rows, model, kdl_arm)
    bench_ik(results, rows, model, kdl_arm)
    print(table(rows, ("kernel", "implementation", "time", "ratio")))
    print(f"load average at end: {load_average():.2f}")


if __name__ == "__main__":
    r: dict = {}
    main(r)
