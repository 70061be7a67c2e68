"""Extension kernels against their peers (issue 2): ProMP evaluation and sampling, batch FK, IK on
TRAC-IK's own protocol, gravity torques. Medians of repeated runs, one core."""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from timing import fmt, median_time, table

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference_kernels import PyKdlArm, random_configs  # noqa: E402

from jaco_teach import kinova_kdl_ext as ext  # noqa: E402
from jaco_teach.kinova.model import ArmModel, default_urdf_path, load_urdf_spec  # noqa: E402

D, K, N = 6, 20, 1000
DURATION, SIGMA = 3.0, 1.0 / (2 * K)


def bench_promp(results: dict, rows: list) -> None:
    from movement_primitives.promp import ProMP

    rng = np.random.default_rng(0)
    w = rng.normal(size=D * K)
    cov = np.diag(rng.uniform(0.01, 0.1, D * K))
    chol = np.linalg.cholesky(cov)
    t = np.linspace(0, DURATION, N)

    mp = ProMP(n_dims=D, n_weights_per_dim=K)
    mp.from_weight_distribution(w, cov)
    phi, dphi, _ = ext.basis(np.linspace(0, 1, N), K, SIGMA)
    W = w.reshape(D, K)

    # Like for like: movement_primitives and the plain product give positions only; the extension
    # is timed both ways (positions only, and positions with velocities against numpy doing both).
    t_ext_pos = median_time(lambda: ext.promp_mean(w, D, N, DURATION, SIGMA, with_velocity=False))
    t_ext = median_time(lambda: ext.promp_mean(w, D, N, DURATION, SIGMA))
    t_np_pos = median_time(lambda: phi @ W.T)
    t_np_posvel = median_time(lambda: (phi @ W.T, dphi @ W.T / DURATION))
    t_mp = median_time(lambda: mp.mean_trajectory(t), repeat=5)
    rows += [
        ("ProMP mean D=6 K=20 N=1000, positions", "extension", fmt(t_ext_pos), ""),
        ("", "numpy, cached basis", fmt(t_np_pos), f"numpy/ext = {t_np_pos / t_ext_pos:.2f}"),
        ("", "movement_primitives 0.9.1", fmt(t_mp), f"speed-up {t_mp / t_ext_pos:.0f}x"),
        ("ProMP mean, positions + velocities", "extension", fmt(t_ext), ""),
        ("", "numpy, cached basis", fmt(t_np_posvel), f"numpy/ext = {t_np_posvel / t_ext:.2f}"),
    ]
    results["promp_mean"] = {"ext_pos_s": t_ext_pos, "ext_posvel_s": t_ext, "numpy_cached_pos_s": t_np_pos,
                             "numpy_cached_posvel_s": t_np_posvel, "movement_primitives_s": t_mp,
                             "speedup_vs_mp": t_mp / t_ext_pos, "simd_level": ext.simd_level()}

    def ext_pair(with_velocity):
        eps = rng.standard_normal((2, D * K))
        return ext.promp_sample(w, chol, eps, D, N, DURATION, SIGMA, with_velocity=with_velocity)

    mp_rng = np.random.RandomState(0)
    t_ext_pair = median_time(lambda: ext_pair(False))
    t_ext_pair_v = median_time(lambda: ext_pair(True))
    t_mp_pair = median_time(lambda: mp.sample_trajectories(t, 2, mp_rng), repeat=5)
    rows += [
        ("Sample + evaluate a pair (N=1000)", "extension, positions", fmt(t_ext_pair), ""),
        ("", "extension, positions + velocities", fmt(t_ext_pair_v), ""),
        ("", "movement_primitives 0.9.1, positions", fmt(t_mp_pair), f"speed-up {t_mp_pair / t_ext_pair:.0f}x"),
    ]
    results["promp_pair"] = {"ext_pos_s": t_ext_pair, "ext_posvel_s": t_ext_pair_v,
                             "movement_primitives_s": t_mp_pair, "speedup_vs_mp": t_mp_pair / t_ext_pair}

    _, demo, _ = ext.promp_mean(w, D, N, DURATION, SIGMA)
    t_fit = median_time(lambda: ext.promp_fit(t, demo, K, SIGMA, 1e-6))
    t_mp_fit = median_time(lambda: ProMP(n_dims=D, n_weights_per_dim=K).imitate([t], [demo]), repeat=3)
    rows += [
        ("Fit one demonstration (N=1000)", "extension (ridge)", fmt(t_fit), ""),
        ("", "movement_primitives 0.9.1 (imitate)", fmt(t_mp_fit), f"speed-up {t_mp_fit / t_fit:.0f}x"),
    ]
    results["promp_fit"] = {"ext_s": t_fit, "movement_primitives_s": t_mp_fit}


def bench_fk(results: dict, rows: list, model: ArmModel, ref: PyKdlArm) -> None:
    import PyKDL as kdl

    Q = random_configs(model, 1000, seed=1)
    t_ext = median_time(lambda: model.fk_batch(Q))
    j = kdl.JntArray(6)
    f = kdl.Frame()
    solver = ref.fk_solver

    def pykdl_loop():
        out = np.empty((len(Q), 3))
        for i, q in enumerate(Q):
            for k in range(6):
                j[k] = q[k]
            solver.JntToCart(j, f)
            out[i] = (f.p[0], f.p[1], f.p[2])
        return out

    t_kdl = median_time(pykdl_loop, repeat=5)
    np.testing.assert_allclose(pykdl_loop(), model.fk_batch(Q)[0], atol=1e-12)
    rows += [
        ("Batch FK, 1000 configurations", "extension fk_batch", fmt(t_ext), ""),
        ("", "PyKDL loop", fmt(t_kdl), f"speed-up {t_kdl / t_ext:.0f}x"),
    ]
    results["fk_batch_1000"] = {"ext_s": t_ext, "pykdl_loop_s": t_kdl, "speedup": t_kdl / t_ext}


def bench_gravity(results: dict, rows: list, model: ArmModel, ref: PyKdlArm) -> None:
    q = random_configs(model, 1, seed=2)[0]
    t_ext = median_time(lambda: model.gravity(q))
    t_kdl = median_time(lambda: ref.gravity(q))
    rows += [
        ("Gravity torques, one call", "extension", fmt(t_ext), ""),
        ("", "PyKDL ChainDynParam", fmt(t_kdl), f"speed-up {t_kdl / t_ext:.1f}x"),
    ]
    results["gravity"] = {"ext_s": t_ext, "pykdl_s": t_kdl}


def bench_ik(results: dict, rows: list, model: ArmModel, ref: PyKdlArm, n: int = 10000) -> None:
    import PyKDL as kdl
    from trac_ik import TracIK

    tol, timeout = 1e-5, 0.005
    Q = random_configs(model, n, seed=3)
    targets = [model.fk(q) for q in Q]
    seed = np.array([0.0, math.pi, math.pi, 0.0, 0.0, 0.0])

    def verified(q, T) -> bool:
        # One yardstick for every solver: our FK, position and angle-axis error each within tol.
        if q is None:
            return False
        T2 = model.fk(np.asarray(q, float))
        dp = np.abs(T2[:3, 3] - T[:3, 3]).max()
        R = T[:3, :3] @ T2[:3, :3].T
        ang = math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2)))
        return dp <= tol * 1.0001 and ang <= tol * math.sqrt(3) * 1.0001

    def run(name, solve):
        ok = 0
        t0 = time.perf_counter()
        sols = [solve(i, T) for i, T in enumerate(targets)]
        elapsed = time.perf_counter() - t0
        ok = sum(verified(q, T) for q, T in zip(sols, targets))
        return name, ok / n, elapsed / n

    out = []
    out.append(run("extension (LM + restarts)", lambda i, T: (lambda r: r.q if r.ok else None)(
        model.ext.ik(T, seed, tol, timeout, i, 60))))
    tracik = TracIK("j2n6s300_link_base", "j2n6s300_end_effector", str(default_urdf_path()), timeout, tol, "Speed")
    out.append(run("TRAC-IK (pytracik 0.0.3, Speed)", lambda i, T: tracik.ik(T[:3, 3], T[:3, :3], seed)))

    lo = kdl.JntArray(6)
    hi = kdl.JntArray(6)
    for k in range(6):
        lo[k] = model.lower[k] if model.limited[k] else -2 * math.pi
        hi[k] = model.upper[k] if model.limited[k] else 2 * math.pi
    fk = kdl.ChainFkSolverPos_recursive(ref.chain)
    vel = kdl.ChainIkSolverVel_pinv(ref.chain)
    nr = kdl.ChainIkSolverPos_NR_JL(ref.chain, lo, hi, fk, vel, 100, tol)
    q_init = kdl.JntArray(6)
    for k in range(6):
        q_init[k] = seed[k]
    q_out = kdl.JntArray(6)

    def kdl_solve(i, T):
        f = kdl.Frame(kdl.Rotation(*T[:3, :3].reshape(-1)), kdl.Vector(*T[:3, 3]))
        if nr.CartToJnt(q_init, f, q_out) < 0:
            return None
        return [q_out[k] for k in range(6)]

    out.append(run("KDL NR_JL (PyKDL, maxiter 100)", kdl_solve))
    tr = out[1]
    for name, succ, mean in out:
        rows.append((f"IK, {n} poses, 1e-5, 5 ms" if name == out[0][0] else "", name,
                     f"{fmt(mean)} mean", f"success {100 * succ:.2f} %"))
    results["ik"] = {name: {"success": succ, "mean_s": mean} for name, succ, mean in out}
    results["ik"]["ext_faster_than_tracik"] = out[0][2] < tr[2]


def main(results: dict) -> None:
    model = ArmModel()
    ref = PyKdlArm(load_urdf_spec())
    rows: list = []
    bench_promp(results, rows)
    bench_fk(results, rows, model, ref)
    bench_gravity(results, rows, model, ref)
    bench_ik(results, rows, model, ref)
    print(table(rows, ("kernel", "implementation", "time", "ratio")))


if __name__ == "__main__":
    r: dict = {}
    main(r)
