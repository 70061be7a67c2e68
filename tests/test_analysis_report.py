"""The fixture study end to end through ``analyze_study``: every figure is a real PNG and every number
in the report's tables is the one worked out by hand from the fixture files (see the comments)."""
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from jaco_teach.analysis.cli import main

FIX = Path(__file__).parent / "fixtures" / "analysis"


def _args(out, **over):
    files = {"satisfaction": FIX / "satisfaction.csv", "sus": FIX / "sus.csv", "ranking": FIX / "ranking.csv"}
    files.update(over)
    a = [str(FIX / "journals"), "-o", str(out)]
    for k, v in files.items():
        a += [f"--{k}", str(v)]
    return a


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    assert main(_args(out)) == 0
    return out, (out / "report.md").read_text(encoding="utf-8")


def _tables(md):
    """{header tuple: list of row tuples} of every Markdown table."""
    out, lines = {}, md.split("\n")
    for i, ln in enumerate(lines):
        if ln.startswith("| ") and i + 1 < len(lines) and lines[i + 1].startswith("|---"):
            head = tuple(c.strip() for c in ln.strip("|").split("|"))
            rows, j = [], i + 2
            while j < len(lines) and lines[j].startswith("| "):
                rows.append(tuple(c.strip() for c in lines[j].strip("|").split("|")))
                j += 1
            out.setdefault(head, []).extend(rows)
    return out


def _table(md, *first_cols):
    for head, rows in _tables(md).items():
        if head[:len(first_cols)] == first_cols:
            return head, rows
    raise AssertionError(f"no table starting with {first_cols}")


FIGURES = ["hits_per_trial", "learning_progress", "decision_time", "session_length", "ranking_distribution",
           "reason_categories", "modality_usage", "sus_per_modality"]


def test_every_figure_is_a_real_png_pdf_and_svg(report):
    out, md = report
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    assert sorted(Path(l).name for l in links) == sorted(f"{n}.png" for n in FIGURES)
    for n in FIGURES:
        assert (out / "figures" / f"{n}.pdf").read_bytes()[:5] == b"%PDF-"
        svg = (out / "figures" / f"{n}.svg").read_text(encoding="utf-8")
        assert svg.lstrip().startswith("<?xml") and "<svg" in svg
        # n in a legend, tick or title; this fixture's hand marks give no distances to draw
        assert ("no ball-to-hole distances recorded" if n == "learning_progress" else "n = ") in svg
        assert f"(figures/{n}.pdf)" in md and f"(figures/{n}.svg)" in md
    import matplotlib.image as mpimg
    for l in links:
        p = out / l
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        img = mpimg.imread(p)
        assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 400
        assert np.ptp(img[..., :3]) > 0.5          # something was drawn, not a blank canvas


def test_per_participant_table(report):
    _, md = report
    _, rows = _table(md, "participant", "group", "first hit (movement)")
    # G1A hits at movements 6 (trial 3, m2) and 7; G1B never (9, 5); G1C movement 3 (its trial-1 mark
    # was corrected to a miss); G2A 2, 3, 4, 7; G2B 5; G2C 8.
    assert rows == [("G1A", "1", "6", "3", "2", "2"), ("G1B", "1", "9", "5", "0", "0"),
                    ("G1C", "1", "3", "2", "1", "1"), ("G2A", "2", "2", "1", "4", "3"),
                    ("G2B", "2", "5", "3", "1", "1"), ("G2C", "2", "8", "4", "1", "1")]


def test_group_summary(report):
    _, md = report
    _, rows = _table(md, "measure", "group", "n", "mean")
    got = {(r[0], r[1]): r[2:7] for r in rows}
    # first hit per movement: G1 6, 9, 3 -> mean 6, SD sqrt((0+9+9)/2) = 3; G2 2, 5, 8 -> 5, 3
    assert got[("first hit (movement)", "1")] == ("3", "6.00", "3.00", "6.00", "")
    assert got[("first hit (movement)", "2")] == ("3", "5.00", "3.00", "5.00", "")
    # per trial: G1 3, 5, 2 -> 3.33, SD sqrt(14/3 / 2) = 1.53; G2 1, 3, 4 -> 2.67, 1.53
    assert got[("first hit (trial)", "1")][1:3] == ("3.33", "1.53")
    assert got[("first hit (trial)", "2")][1:4] == ("2.67", "1.53", "3.00")
    # hits: G1 2, 0, 1 (total 3, SD 1); G2 4, 1, 1 (total 6, SD sqrt(3) = 1.73)
    assert got[("hits (movements)", "1")] == ("3", "1.00", "1.00", "1.00", "3")
    assert got[("hits (movements)", "2")] == ("3", "2.00", "1.73", "1.00", "6")
    assert got[("trials with a hit", "2")] == ("3", "1.67", "1.15", "1.00", "5")
    paper = {(r[0], r[1]): r[7] for r in rows}
    assert paper[("first hit (movement)", "1")] == "34.60 (27.93)"


def test_group_tests(report):
    _, md = report
    _, rows = _table(md, "measure", "n1 / n2", "U")
    got = {r[0]: r for r in rows}
    # first hit per movement 6 9 3 | 2 5 8, no ties: U = 2 + 3 + 1 = 6; U of 3 vs 3 takes 0..9 with
    # counts 1 1 2 3 3 3 3 2 1 1, P(U >= 6) = 7/20 -> two-sided 0.70, exact and permutation alike
    r = got["first hit (movement)"]
    assert r[1:3] == ("3 / 3", "6.0") and r[5] == "0.7000" and r[6] == "0.7000"
    assert r[7] == "exact (all relabellings)"
    # Z without ties: (6 - 4.5) / sqrt(9 * 7 / 12) = 0.6547; p = erfc(|Z| / sqrt 2)
    z = 1.5 / math.sqrt(63 / 12)
    assert r[3] == f"{z:.4f}" and r[4] == f"{math.erfc(z / math.sqrt(2)):.4f}"
    # hits 2 0 1 | 4 1 1: U = 3, permutation p = 0.70 (enumerated in test_analysis_stats)
    assert got["hits (movements)"][2] == "3.0" and got["hits (movements)"][6] == "0.7000"
    # first hit per trial 3 5 2 | 1 3 4 has a tie (3): scipy's exact p is flagged
    assert "ties ignored" in got["first hit (trial)"][5]


def test_first_hit_trial_permutation_by_hand(report):
    _, md = report
    _, rows = _table(md, "measure", "n1 / n2", "U")
    r = {row[0]: row for row in rows}["first hit (trial)"]
    # 3 5 2 | 1 3 4: midranks 1:1 2:2 3:3.5 4:5 5:6; R(x) = 3.5 + 6 + 2 = 11.5, U = 11.5 - 6 = 5.5.
    # Rank sums of the 20 triples of {1, 2, 3.5a, 3.5b, 5, 6}:
    #   both 3.5s + one of 1, 2, 5, 6:            8, 9, 12, 13
    #   one 3.5 (two ways) + a pair of 1, 2, 5, 6: 6.5, 9.5, 10.5, 10.5, 11.5, 14.5, each twice
    #   no 3.5:                                    8, 9, 12, 13
    # R <= 11.5: 2 + 10 + 2 = 14 of 20; R >= 11.5: 2 + 4 + 2 = 8 of 20 -> p = 2 * 8/20 = 0.80
    assert r[2] == "5.5" and r[6] == "0.8000"


def test_hits_per_trial_table(report):
    _, md = report
    _, rows = _table(md, "trial", "Group 1 (%)")
    # trial 1: only G2A hits; 2: G1C, G2A; 3: G1A, G2B; 4: G1A, G2A, G2C
    assert rows == [("1", "0.0", "33.3"), ("2", "33.3", "33.3"), ("3", "33.3", "33.3"), ("4", "33.3", "66.7")]


def test_satisfaction(report):
    _, md = report
    _, rows = _table(md, "group", "n", "mean", "SD")
    assert rows[0][:4] == ("1", "3", "3.00", "1.00") and rows[1][:4] == ("2", "3", "4.33", "0.58")
    # Kruskal-Wallis worked in test_analysis_stats: H = 7/3 * 35/31, chi2(1) survival erfc(sqrt(H/2))
    h = 7 / 3 * 35 / 31
    assert f"H = chi2(1, N = 6) = {h:.4f}, p = {math.erfc(math.sqrt(h / 2)):.4f}" in md


def test_sus(report):
    _, md = report
    _, rows = _table(md, "modality", "n", "mean", "SD", "median")
    got = {r[0]: r[1:5] for r in rows}
    # each answer sheet is (odd a, even b) repeated: score = 12.5 (a - b + 4)
    assert got["guidance"] == ("3", "87.50", "12.50", "87.50")       # 87.5 75 100
    assert got["exploration"] == ("3", "50.00", "12.50", "50.00")    # 50 37.5 62.5
    assert got["fallback"] == ("3", "66.67", "19.09", "62.50")       # 62.5 50 87.5
    assert got["demonstration"] == ("1", "25.00", "n/a", "25.00")
    # Friedman over 5 modalities, 3 people: rank sums g 13, c 7, e 4, s 13, f 8
    # chi2 = 12/(3*5*6) * 467 - 54 = 8.2667; chi2(4) survival e^(-x/2) (1 + x/2)
    x = 12 / 90 * 467 - 54
    assert f"chi2(4, N = 3) = {x:.4f}, p = {math.exp(-x / 2) * (1 + x / 2):.4f}" in md
    assert "(excluded: demonstration)" in md
    _, pairs = _table(md, "a", "b", "n", "non-zero")
    pg = {(r[0], r[1]): r for r in pairs}
    # guidance - exploration = 37.5 37.5 37.5: R+ = 6 of flips {0, 2, 2, 2, 4, 4, 4, 6} -> p = 2/8
    assert pg[("guidance", "exploration")][4:8] == ("0.0", "37.50", "0.2500", "1.0000")
    assert len(pairs) == 10 and all(r[7] == "1.0000" for r in pairs)   # Holm: 10 x 0.25 > 1
    # every difference positive: matched-pairs rank-biserial r = 1, and every resample says the same
    assert pg[("guidance", "exploration")][8:] == ("1.000", "[1.000, 1.000] (percentile)")


def test_ranking(report):
    _, md = report
    _, rows = _table(md, "modality", "n", "rank 1")
    got = {r[0]: r[1:] for r in rows}
    assert got["guidance"] == ("3", "66.7", "33.3", "0.0", "0.0", "0.0", "0.0")     # ranks 1, 2, 1
    assert got["exploration"] == ("3", "0.0", "0.0", "0.0", "33.3", "66.7", "0.0")  # 5, 5, 4
    assert got["demonstration"] == ("1", "0.0", "0.0", "0.0", "0.0", "0.0", "100.0")
    _, cats = _table(md, "category", "total")
    assert cats[0] == ("goal efficiency", "4", "3", "1", "0", "0", "0", "0")
    assert len(cats) == 6                      # the empty category of G2A's fallback is not counted


def test_usage(report):
    _, md = report
    _, rows = _table(md, "modality", "participants (%)")
    got = {r[0]: r[1:] for r in rows}
    # 14 uses: guidance 2, correction 3, demonstration 1, exploration 2, speed 3, save 2, load 1
    assert got["correction"] == ("66.67", f"{300 / 14:.2f}", "3")
    assert got["speed"] == ("100.00", f"{300 / 14:.2f}", "3")
    assert got["demonstration"] == ("33.33", f"{100 / 14:.2f}", "1")
    assert got["fallback (load)"] == ("33.33", f"{100 / 14:.2f}", "1")     # readable names, not fallback_load
    assert sum(int(r[3]) for r in rows) == 14


def _spearman(x, y):
    def ranks(v):
        v = np.asarray(v, float)
        return np.array([np.mean(np.flatnonzero(np.sort(v) == a)) + 1 for a in v])
    return float(np.corrcoef(ranks(x), ranks(y))[0, 1])


def test_correlations(report):
    _, md = report
    _, rows = _table(md, "variable", "n", "rho")
    got = {r[0]: r[1:] for r in rows}
    hits = [1, 2, 0, 1, 0, 0, 1, 0, 0, 0, 0, 1]              # G2A, G2B, G2C trials 1..4
    speed_uses = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1]
    speed_factor = [1, 1.2, 1.2, 1.2, 1, 1, 1.5, 1.5, 1, 1, 1, 1]
    explo_level = [2, 2, 1, 1, 2, 3, 3, 3, 2, 2, 2, 2]
    assert got["speed"][:2] == ("12", f"{_spearman(speed_uses, hits):.4f}")
    assert got["speed factor"][1] == f"{_spearman(speed_factor, hits):.4f}"
    assert got["exploration level"][1] == f"{_spearman(explo_level, hits):.4f}"


def test_malformed_input_exits_2_and_names_the_place(tmp_path, capsys):
    bad = tmp_path / "sat.csv"
    bad.write_text("participant,group,satisfaction\nG1A,1,3\nG1B,1,seven\n", encoding="utf-8")
    assert main(_args(tmp_path / "out", satisfaction=bad)) == 2
    err = capsys.readouterr().err
    assert f"{bad}, line 3, column 3 (satisfaction)" in err
    wrong_group = tmp_path / "sat2.csv"
    wrong_group.write_text("participant,satisfaction,group\nG1A,3,2\n", encoding="utf-8")
    assert main(_args(tmp_path / "out", satisfaction=wrong_group)) == 2
    assert "line 2, column 3 (group)" in capsys.readouterr().err
    jdir = tmp_path / "journals"
    shutil.copytree(FIX / "journals", jdir)
    with open(jdir / "G1A.jsonl", "a", encoding="utf-8") as fh:
        fh.write('{"v": 1, "seq": 31, "t": 1.0, "type": "hit_mark", "trial": 9, "movement": 1, "hit": true}\n')
    assert main([str(jdir), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "G1A.jsonl, line 32, column" in err and "trial 9" in err


def test_known_study_report(tmp_path):
    """The "known" fixture (see test_analysis_tables) through the command line: the cross-check, the
    encoding note, effect sizes worked out by hand, and the learning-progress figure with its n."""
    k = FIX / "known"
    out = tmp_path / "r"
    assert main([str(k / "journals"), "--satisfaction", str(k / "satisfaction.csv"), "--sus", str(k / "sus.csv"),
                 "--ranking", str(k / "ranking.csv"), "-o", str(out), "--formats", "png,svg", "--lang", "de",
                 "--bootstrap-resamples", "999", "--no-progress"]) == 0
    md = (out / "report.md").read_text(encoding="utf-8")
    assert "'K2-A' has no journal (did you mean K2A?); not counted" in md
    assert "no row for 1 participant(s) with a journal: K2B" in md
    assert "read as Windows-1252" in md
    _, rows = _table(md, "measure", "n1 / n2", "U")
    got = {r[0]: r for r in rows}
    # hits 1 0 | 2 0: pairs (1,2) < (1,0) > (0,2) < (0,0) = -> delta = (1 - 2) / 4 = -0.25 = 2U/4 - 1, U = 1.5
    assert got["hits (movements)"][2] == "1.5" and got["hits (movements)"][9] == "-0.250"
    # first hit per movement 3 5 | 2 5: (3,2) > (3,5) < (5,2) > (5,5) = -> +0.25
    assert got["first hit (movement)"][9] == "0.250"
    # decision time medians 2.5 4 | 5 0 -> delta 0; session length 31/60, 118.5/60 | 25/60, 12/60 -> +1
    assert got["decision time (s, participant median)"][9] == "0.000"
    assert got["session length (min)"][9] == "1.000"
    _, prog = _table(md, "trial", "G1 n", "G1 median (m)")
    # best distances: G1 trial 1: 0.4 0.6, trial 2: 0.0 0.2; G2 trial 1: 0.0 0.5, trial 2: 0.0 0.35
    assert prog == [("1", "2", "0.500", "0.450-0.550", "2", "0.250", "0.125-0.375"),
                    ("2", "2", "0.100", "0.050-0.150", "2", "0.175", "0.087-0.262")]   # 0.0875, 0.2625 in binary
    svg = (out / "figures" / "learning_progress.svg").read_text(encoding="utf-8")
    assert "Gruppe 1 (n = 2)" in svg and "Gruppe 2 (n = 2)" in svg and "Durchgang" in svg
    assert not (out / "figures" / "learning_progress.pdf").exists()
    for name in ("executions", "trials", "participants"):
        assert (out / "data" / f"{name}.csv").is_file() and (out / "data" / f"{name}.parquet").is_file()
