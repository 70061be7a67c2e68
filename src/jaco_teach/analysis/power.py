"""Power analysis by simulation: how likely a study of n participants per group finds the paper's group
differences (more hits, an earlier first hit in Group 2) with the tests the report uses.

One task per study seed: the simulated study ``study.simulate.run_study(N, N, seed=seed)`` with the
largest N asked for, and for every n the comparison of its first n participants per group. Studies of
different n with the same seed are therefore nested (the n = 10 study is the first ten participants of
the n = 20 one; simulate_study seeds participants by their index, so its ``--n1 10 --n2 10`` study is
exactly that one): common random numbers, which keep the power curve smooth; each n's power is still
the share over independent seeds. Per study and n: the Mann-Whitney comparison of hits (movements,
0..2T) and of the first hit (per movement, never = 2T + 1) by ``analysis.stats.compare_groups`` (the
report's permutation test, seeded with the study seed), and Cliff's delta of Group 2 against Group 1.

Power at n = share of studies with p < alpha *and* the effect in the paper's direction (Group 2 more
hits; Group 2 earlier first hit), with a 95 % Clopper-Pearson interval; the two-sided rejection rate
(either direction) is reported beside it.

Execution: in this process (``jobs=1``), on local processes (default, all cores), or on a Dask
distributed cluster (``scheduler="tcp://HOST:8786"`` or a ``distributed.Client``). Results do not
depend on where they ran: every number is a function of the seed, rows are sorted before use, and the
workers' configuration is checked against the client's (:func:`fingerprint`) before any work.
"""
from __future__ import annotations

import concurrent.futures as cf
import contextlib
import hashlib
import json
import multiprocessing as mp
import os
import sys
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy import stats

from .effects import cliffs_delta
from .stats import compare_groups

__all__ = ["PowerConfig", "study_rows", "run_power", "summarise", "fingerprint", "PowerError", "local_cluster"]


class PowerError(RuntimeError):
    """The power analysis cannot run as asked (bad settings, a cluster that differs or fails)."""


@dataclass(frozen=True)
class PowerConfig:
    """What to simulate and how to test it.

    ``ns``: participants per group to evaluate (each >= 2); ``studies``: studies per n (seeds
    ``seed``..``seed + studies - 1``); ``n_trials``: trials per participant; ``learner_yaml``: the text
    of a learner YAML (None = the workers' config/learner.yaml) and ``learner_name`` its file name for
    the record; ``alpha``: two-sided level; ``resamples`` and ``exact_limit``: of the permutation tests
    (exact enumeration up to ``exact_limit`` relabellings, else Monte Carlo).
    """
    ns: Tuple[int, ...]
    studies: int
    seed: int = 0
    n_trials: int = 40
    learner_yaml: Optional[str] = None
    learner_name: str = "config/learner.yaml"
    alpha: float = 0.05
    resamples: int = 10_000
    exact_limit: int = 20_000

    def check(self) -> None:
        """Raise :class:`PowerError` on settings that cannot give a result."""
        if not self.ns or any(int(n) != n or n < 2 for n in self.ns):
            raise PowerError(f"n per group must be whole numbers >= 2, got {list(self.ns)}")
        if max(self.ns) > 1999:
            raise PowerError("n per group must be below 2000 (simulate_study's seeds of the two groups would overlap)")
        if self.studies < 1 or self.n_trials < 1:
            raise PowerError("studies and trials must be at least 1")
        if not 0.0 < self.alpha < 1.0:
            raise PowerError(f"alpha must be in (0, 1), got {self.alpha}")
        if self.resamples < 100:
            raise PowerError("permutation resamples must be at least 100")


# --------------------------------------------------------------------------------------------------
# What runs on a worker
# --------------------------------------------------------------------------------------------------

def fingerprint() -> Dict[str, str]:
    """What must be equal on the client and every worker for equal results: hashes of the task and
    default learner configuration and the arm model, and the numpy, scipy and jaco_teach extension
    builds (the SIMD level of the compiled kernels changes floating-point results in the last bits)."""
    import scipy

    from jaco_teach import kinova_kdl_ext as ext
    from jaco_teach.config import package_path
    out = {}
    for rel in (("config", "task.yaml"), ("config", "learner.yaml"), ("urdf", "j2n6s300.urdf")):
        out["/".join(rel)] = hashlib.sha256(package_path(*rel).read_bytes()).hexdigest()[:16]
    out.update(numpy=np.__version__, scipy=scipy.__version__, simd_level=str(ext.simd_level()))
    return out


def _learner_path(yaml_text: Optional[str]) -> Optional[str]:
    # A worker on another machine has no access to the client's files: the YAML travels as text and is
    # written once per worker under a name made of its hash.
    if yaml_text is None:
        return None
    digest = hashlib.sha256(yaml_text.encode("utf-8")).hexdigest()[:20]
    d = Path(tempfile.gettempdir()) / "jaco_teach_power"
    d.mkdir(parents=True, exist_ok=True)
    p = d / f"learner_{digest}.yaml"
    if not p.exists():
        tmp = p.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(yaml_text, encoding="utf-8")
        os.replace(tmp, p)
    return str(p)


def study_rows(seed: int, cfg: PowerConfig) -> List[dict]:
    """Simulate the study of ``seed`` with max(cfg.ns) participants per group and test it at every n
    of ``cfg.ns``; one row per n (plain floats and ints, JSON-able)."""
    from jaco_teach.study.simulate import run_study
    nmax = max(cfg.ns)
    recs = run_study(nmax, nmax, cfg.n_trials, int(seed), jobs=1, progress=False,
                     learner_config=_learner_path(cfg.learner_yaml))
    # participants in the order of their seeds (their index), whatever the ids sort like
    g = {k: sorted((r for r in recs if r["group"] == k), key=lambda r: r["seed"]) for k in (1, 2)}
    rows = []
    for n in sorted(cfg.ns):
        a, b = g[1][:n], g[2][:n]
        row: Dict[str, Any] = {"seed": int(seed), "n": int(n)}
        for key, name in (("hits", "hits"), ("first_hit_movement", "first_hit")):
            x = np.array([r[key] for r in a], float)
            y = np.array([r[key] for r in b], float)
            res = compare_groups(x, y, exact_limit=cfg.exact_limit, n_resamples=cfg.resamples, seed=int(seed))
            row[f"{name}_g1_mean"] = float(x.mean())
            row[f"{name}_g2_mean"] = float(y.mean())
            row[f"{name}_p"] = float(res.p_permutation)
            row[f"{name}_delta_g2"] = float(cliffs_delta(y, x))      # > 0: Group 2 larger
        row["never_hit_g1"] = int(sum(r["hits"] == 0 for r in a))
        row["never_hit_g2"] = int(sum(r["hits"] == 0 for r in b))
        rows.append(row)
    return rows


# --------------------------------------------------------------------------------------------------
# Running the studies
# --------------------------------------------------------------------------------------------------

@contextlib.contextmanager
def _children_import_like_me():
    # Spawned processes (Dask's nannies spawn their workers) start with this process's sys.path. In a
    # catkin devel space the generated jaco_teach/__init__.py puts the source folder first on
    # sys.path, so a child would import the bare source package, which lacks the compiled extension
    # of the devel space. While children start, the folder this process imported jaco_teach from
    # comes first.
    import jaco_teach
    home = str(Path(jaco_teach.__file__).resolve().parent.parent)
    saved = list(sys.path)
    sys.path[:] = [home] + [p for p in saved if p != home]
    try:
        yield
    finally:
        sys.path[:] = saved


def local_cluster(n_workers: int = 2):
    """A ``distributed.LocalCluster`` of ``n_workers`` single-threaded worker processes on loopback
    (no dashboard) whose workers import jaco_teach as this process does, and a ``Client`` on it;
    returns (cluster, client); close both (client first) when done."""
    from distributed import Client, LocalCluster
    with _children_import_like_me():
        cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, silence_logs=40)
    return cluster, Client(cluster)


@dataclass
class PowerRun:
    """Every study row (sorted by n, seed), the per-n summary and where it ran."""
    config: PowerConfig
    rows: List[dict]
    summary: List[dict]
    where: str
    workers: Dict[str, Dict[str, str]] = field(default_factory=dict)


def _bar(total: int, progress: bool):
    if not progress:
        return None
    from tqdm import tqdm
    return tqdm(total=total, desc="studies", unit="study", file=sys.stderr)


class _Checkpoint:
    """Every finished study's rows appended to a JSON-lines file as it arrives, so that a run stopped
    part-way (a shared machine, a lost cluster) resumes where it was: the first line records the
    settings, each further line one study; a torn last line is ignored."""

    def __init__(self, path: Optional[Path], cfg: PowerConfig) -> None:
        self.path = path
        self.done: Dict[int, List[dict]] = {}
        if path is None:
            return
        head = json.dumps({"power_checkpoint": 1, "config": config_record(cfg)}, sort_keys=True)
        if path.exists():
            lines = path.read_text(encoding="utf-8").split("\n")
            if lines[0] != head:
                raise PowerError(f"{path} holds studies of other settings; delete it (or give another output "
                                 f"folder) to start afresh")
            for raw in lines[1:]:
                try:
                    rec = json.loads(raw)
                except ValueError:
                    continue            # the torn last line of an interrupted run
                if isinstance(rec, dict) and isinstance(rec.get("rows"), list):
                    self.done[int(rec["seed"])] = rec["rows"]
            text = "\n".join([head] + [json.dumps({"seed": k, "rows": v}) for k, v in sorted(self.done.items())])
            path.write_text(text + "\n", encoding="utf-8")       # drops a torn tail before appending
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(head + "\n", encoding="utf-8")

    def add(self, rows: List[dict]) -> None:
        if self.path is not None and rows:
            with open(self.path, "a", encoding="utf-8") as fh:
                fh.write(json.dumps({"seed": rows[0]["seed"], "rows": rows}) + "\n")
                fh.flush()


def _collect(futures, completed: Callable, bar, ckpt: "_Checkpoint") -> List[dict]:
    rows: List[dict] = []
    try:
        for fut in completed(futures):
            got = fut.result()
            ckpt.add(got)
            rows += got
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return rows


def _check_workers(client, cfg: PowerConfig) -> Dict[str, Dict[str, str]]:
    mine = fingerprint()
    try:
        theirs = client.run(fingerprint)
    except Exception as exc:  # the cluster's own errors come in many types; say which and where
        raise PowerError(f"the Dask workers could not report their set-up ({type(exc).__name__}: {exc}); "
                         f"is jaco_teach importable on every worker?") from exc
    if not theirs:
        raise PowerError("the Dask cluster has no workers")
    for addr, fp in theirs.items():
        diff = {k: (mine.get(k), fp.get(k)) for k in set(mine) | set(fp) if mine.get(k) != fp.get(k)}
        if diff:
            raise PowerError(f"worker {addr} differs from this machine in {diff} (this machine first): results "
                             f"would not be those of a local run; install the same jaco_teach build there")
    return theirs


def run_power(cfg: PowerConfig, *, jobs: Optional[int] = None, scheduler: Any = None,
              progress: bool = True, connect_timeout: float = 30.0,
              checkpoint: Optional[os.PathLike] = None) -> PowerRun:
    """Run ``cfg.studies`` studies and summarise them (see the module docstring).

    ``jobs``: local processes (None = all cores, 1 = in this process); ``scheduler``: a Dask scheduler
    address (``tcp://HOST:8786``), ``local:N`` (a :func:`local_cluster` of N workers, to try the
    Dask path on one machine) or a ``distributed.Client``; it overrides ``jobs``;
    ``connect_timeout``: seconds to wait for the scheduler; ``checkpoint``: a JSON-lines file that
    keeps every finished study, and whose studies are not run again (same settings only).
    """
    cfg.check()
    ckpt = _Checkpoint(Path(checkpoint) if checkpoint is not None else None, cfg)
    seeds = [s for s in range(cfg.seed, cfg.seed + cfg.studies) if s not in ckpt.done]
    bar = _bar(cfg.studies, progress)
    if bar is not None and ckpt.done:
        bar.update(len(ckpt.done))
    workers: Dict[str, Dict[str, str]] = {}
    cluster = None
    if isinstance(scheduler, str) and scheduler.startswith("local:"):
        try:
            n_local = int(scheduler[6:])
        except ValueError:
            n_local = 0
        if n_local < 1:
            raise PowerError(f"scheduler {scheduler!r}: local:N needs N >= 1 workers")
        cluster, scheduler = local_cluster(n_local)
    if scheduler is not None:
        from distributed import Client, as_completed
        own = not isinstance(scheduler, Client) or cluster is not None
        try:
            client = scheduler if isinstance(scheduler, Client) else Client(scheduler, timeout=f"{connect_timeout}s")
        except (OSError, TimeoutError) as exc:
            if bar is not None:
                bar.close()
            raise PowerError(f"cannot reach the Dask scheduler {scheduler}: {exc}") from None
        try:
            workers = _check_workers(client, cfg)
            where = f"Dask scheduler {client.scheduler.address} ({len(workers)} workers)"
            futures = client.map(study_rows, seeds, cfg=cfg, pure=False)
            rows = _collect(futures, as_completed, bar, ckpt)
        finally:
            if own:
                client.close()
            if cluster is not None:
                cluster.close()
    elif jobs == 1:
        rows = []
        for s in seeds:
            got = study_rows(s, cfg)
            ckpt.add(got)
            rows += got
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
        where = "this process"
    else:
        jobs = max(1, jobs or os.cpu_count() or 1)
        with cf.ProcessPoolExecutor(jobs, mp_context=mp.get_context("fork")) as pool:
            rows = _collect([pool.submit(study_rows, s, cfg) for s in seeds], cf.as_completed, bar, ckpt)
        where = f"{jobs} local processes"
    if ckpt.done:
        where += f" ({len(ckpt.done)} studies from the checkpoint {checkpoint})"
    rows += [r for got in ckpt.done.values() for r in got]
    rows.sort(key=lambda r: (r["n"], r["seed"]))
    return PowerRun(cfg, rows, summarise(rows, cfg.alpha), where, workers)


# --------------------------------------------------------------------------------------------------
# Summary
# --------------------------------------------------------------------------------------------------

def _share(k: int, total: int) -> Tuple[float, float, float]:
    lo, hi = stats.binomtest(k, total).proportion_ci(0.95, method="exact")
    return k / total, float(lo), float(hi)


def summarise(rows: Sequence[dict], alpha: float) -> List[dict]:
    """Per n: studies, power of the hits and first-hit comparisons (share with p < ``alpha`` in the
    paper's direction) with 95 % Clopper-Pearson intervals, two-sided rejection rates, and the median
    effect sizes and mean group figures over the studies."""
    out = []
    for n in sorted({r["n"] for r in rows}):
        rs = [r for r in rows if r["n"] == n]
        total = len(rs)
        row: Dict[str, Any] = {"n": n, "studies": total}
        for name, sign in (("hits", 1.0), ("first_hit", -1.0)):
            sig = [r[f"{name}_p"] < alpha for r in rs]
            right = [sign * r[f"{name}_delta_g2"] > 0 for r in rs]
            k = sum(s and d for s, d in zip(sig, right))
            pw, lo, hi = _share(k, total)
            row[f"power_{name}"], row[f"power_{name}_lo"], row[f"power_{name}_hi"] = pw, lo, hi
            row[f"reject_{name}_two_sided"] = sum(sig) / total
            row[f"median_delta_{name}"] = float(np.median([r[f"{name}_delta_g2"] for r in rs]))
            row[f"{name}_g1_mean"] = float(np.mean([r[f"{name}_g1_mean"] for r in rs]))
            row[f"{name}_g2_mean"] = float(np.mean([r[f"{name}_g2_mean"] for r in rs]))
        out.append(row)
    return out


def config_record(cfg: PowerConfig) -> dict:
    """The configuration as JSON-able dict (the learner YAML by name and hash, not its text)."""
    d = asdict(cfg)
    text = d.pop("learner_yaml")
    d["learner_sha256"] = None if text is None else hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
    d["ns"] = list(cfg.ns)
    return d
