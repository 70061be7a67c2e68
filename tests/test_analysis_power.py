"""The power analysis: its summary by hand, its studies are simulate_study's, and the same seeds give the
same numbers in this process, on local processes and on a Dask cluster (a LocalCluster of two worker
processes on loopback)."""
import pytest

from jaco_teach.analysis import power as P
from jaco_teach.analysis.power_cli import main

TINY = P.PowerConfig(ns=(2, 3), studies=3, seed=5, n_trials=3, resamples=200)


def test_summary_by_hand():
    rows = [  # n = 4: three studies; hits significant in the right direction twice, once the wrong way
        {"n": 4, "hits_p": 0.01, "hits_delta_g2": 0.5, "first_hit_p": 0.2, "first_hit_delta_g2": -0.4,
         "hits_g1_mean": 1.0, "hits_g2_mean": 3.0, "first_hit_g1_mean": 60.0, "first_hit_g2_mean": 30.0},
        {"n": 4, "hits_p": 0.04, "hits_delta_g2": 0.25, "first_hit_p": 0.01, "first_hit_delta_g2": -0.8,
         "hits_g1_mean": 2.0, "hits_g2_mean": 4.0, "first_hit_g1_mean": 50.0, "first_hit_g2_mean": 20.0},
        {"n": 4, "hits_p": 0.03, "hits_delta_g2": -0.6, "first_hit_p": 0.01, "first_hit_delta_g2": 0.7,
         "hits_g1_mean": 3.0, "hits_g2_mean": 0.0, "first_hit_g1_mean": 10.0, "first_hit_g2_mean": 40.0},
    ]
    (s,) = P.summarise(rows, 0.05)
    assert s["studies"] == 3 and s["power_hits"] == pytest.approx(2 / 3) and s["reject_hits_two_sided"] == 1.0
    assert s["power_first_hit"] == pytest.approx(1 / 3) and s["reject_first_hit_two_sided"] == pytest.approx(2 / 3)
    # Clopper-Pearson for 2 of 3: [0.0943, 0.9916]
    assert (round(s["power_hits_lo"], 4), round(s["power_hits_hi"], 4)) == (0.0943, 0.9916)
    assert s["median_delta_hits"] == 0.25 and s["hits_g2_mean"] == pytest.approx(7 / 3)


def test_nested_studies_are_simulate_studys():
    from jaco_teach.study.simulate import run_study
    rows = {r["n"]: r for r in P.study_rows(5, TINY)}
    for n in (2, 3):
        recs = run_study(n, n, 3, 5, jobs=1, progress=False)
        for g in (1, 2):
            hits = [r["hits"] for r in recs if r["group"] == g]
            first = [r["first_hit_movement"] for r in recs if r["group"] == g]
            assert rows[n][f"hits_g{g}_mean"] == sum(hits) / n
            assert rows[n][f"first_hit_g{g}_mean"] == sum(first) / n


def test_same_numbers_here_on_local_processes_and_on_dask():
    distributed = pytest.importorskip("distributed")
    here = P.run_power(TINY, jobs=1, progress=False)
    local = P.run_power(TINY, jobs=2, progress=False)
    cluster, client = P.local_cluster(2)           # two worker processes on 127.0.0.1
    try:
        assert len(client.scheduler_info()["workers"]) == 2
        assert all(a.startswith("tcp://127.0.0.1:") for a in client.scheduler_info()["workers"])
        dask = P.run_power(TINY, scheduler=client, progress=False)
    finally:
        client.close()
        cluster.close()
    assert len(here.rows) == 6 and local.rows == here.rows and dask.rows == here.rows
    assert dask.summary == here.summary and "2 workers" in dask.where
    assert all(fp == P.fingerprint() for fp in dask.workers.values())


class _FakeClient:
    def __init__(self, fp):
        self.fp = fp

    def run(self, fn):
        return {"tcp://10.0.0.9:40000": self.fp}


def test_a_worker_that_differs_is_refused():
    fp = dict(P.fingerprint(), **{"config/task.yaml": "0" * 16})
    with pytest.raises(P.PowerError, match="worker tcp://10.0.0.9:40000 differs.*config/task.yaml"):
        P._check_workers(_FakeClient(fp), TINY)
    with pytest.raises(P.PowerError, match="no workers"):
        P._check_workers(type("C", (), {"run": lambda self, fn: {}})(), TINY)


def test_command_line_errors(tmp_path, capsys):
    assert main(["--n", "1,5", "--studies", "2", "-o", str(tmp_path), "--no-progress"]) == 2
    assert "whole numbers >= 2" in capsys.readouterr().err
    bad = tmp_path / "learner.yaml"
    bad.write_text("promp: {n_basis: -3}\n")
    assert main(["--learner-config", str(bad), "-o", str(tmp_path), "--no-progress"]) == 2
    assert "--learner-config" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--n", "ten"])


def test_an_unreachable_scheduler(tmp_path):
    with pytest.raises(P.PowerError, match="cannot reach the Dask scheduler tcp://127.0.0.1:9"):
        P.run_power(TINY, scheduler="tcp://127.0.0.1:9", progress=False, connect_timeout=2)


def test_outputs(tmp_path):
    run = P.run_power(TINY, jobs=1, progress=False)
    from jaco_teach.analysis.power_cli import write_outputs
    paths = write_outputs(run, tmp_path, 1.0, formats=("png", "svg"))
    assert sorted(p.name for p in paths) == ["power.json", "power.md", "power.png", "power.svg",
                                             "power_studies.csv", "power_table.csv"]
    md = (tmp_path / "power.md").read_text()
    assert "| 2 | 3 |" in md and "| 3 | 3 |" in md and "seeds 5..7" in md
    assert "more hits in Group 2" in (tmp_path / "power.svg").read_text()


def test_a_stopped_run_resumes_from_its_checkpoint(tmp_path):
    ck = tmp_path / "ck.jsonl"
    full = P.run_power(TINY, jobs=1, progress=False, checkpoint=ck)
    lines = ck.read_text().split("\n")
    assert len(lines) == 1 + 3 + 1                      # settings, three studies, the final newline
    ck.write_text("\n".join(lines[:3]) + '\n{"seed": 7, "ro')   # two studies kept, then a torn line
    again = P.run_power(TINY, jobs=1, progress=False, checkpoint=ck)
    assert again.rows == full.rows and "2 studies from the checkpoint" in again.where
    with pytest.raises(P.PowerError, match="other settings"):
        P.run_power(P.PowerConfig(ns=(2,), studies=1, n_trials=3), jobs=1, progress=False, checkpoint=ck)


def test_the_script_on_a_local_dask_cluster(tmp_path):
    """The command line's own Dask path: its workers are spawned processes that import the script
    again, which must not start another analysis."""
    import subprocess
    import sys
    from pathlib import Path
    script = Path(__file__).resolve().parent.parent / "scripts" / "power_analysis"
    r = subprocess.run([sys.executable, str(script), "--n", "2", "--studies", "2", "--trials", "2",
                        "--resamples", "200", "--scheduler", "local:1", "-o", str(tmp_path), "--formats", "png",
                        "--no-progress"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "on Dask scheduler tcp://127.0.0.1:" in r.stdout and "(1 workers)" in r.stdout
