"""Learner latency (issue 3): time from a participant's feedback to the next checked pair being ready
(PIBB^2 update + two draws, redraws included, trajectories generated, speed factor applied, safety
check with batch FK). Measured along real simulated sessions (Group 2 participants, 40 trials each,
so the kept history grows to 80 samples); the judge's minigolf time is not counted. One core."""
from __future__ import annotations

import statistics
import time

import numpy as np

from timing import fmt, table

from jaco_teach.learning.factory import default_parts, make_learner
from jaco_teach.learning.feedback import Feedback
from jaco_teach.task.execution import judge
from jaco_teach.task.participants import SimulatedParticipant, participant_params

SESSIONS, TRIALS = 8, 40


def _session(seed: int, lat: list, upd: list, prop: list, redraws: list) -> None:
    parts = default_parts()
    lr = make_learner(seed, parts)
    person = SimulatedParticipant(2, seed + 1, parts.task, participant_params(parts.task.participants))
    pair = lr.propose_pair()
    for trial in range(1, TRIALS + 1):
        outs = [judge(tr.t, tr.q, parts.arm, parts.task) for tr in pair.trajectories]
        ans, _ = person.answer((outs[0], outs[1]), trial, lr.n_fallbacks() > 0)
        f = Feedback(ans.preference, ans.guidance, ans.correction, ans.save_fallback)
        t0 = time.perf_counter()
        lr.give_feedback(pair.pair_id, f)
        t1 = time.perf_counter()
        pair = lr.propose_pair()
        t2 = time.perf_counter()
        lat.append(t2 - t0)
        upd.append(t1 - t0)
        prop.append(t2 - t1)
        redraws.append(sum(pair.redraws))
        if ans.speed is not None:
            lr.set_speed(ans.speed)     # the pending pair is retimed; not part of the measured path


def main(results: dict) -> None:
    default_parts()   # build the model and fit the initial swing outside the measurement
    lat, upd, prop, redraws = [], [], [], []
    for s in range(SESSIONS):
        _session(1000 + 7 * s, lat, upd, prop, redraws)
    q = lambda a, p: float(np.quantile(a, p))  # noqa: E731
    rows = [("feedback -> next checked pair", fmt(statistics.median(lat)), fmt(q(lat, 0.9)), fmt(q(lat, 0.99)),
             fmt(max(lat))),
            ("  PIBB^2 update", fmt(statistics.median(upd)), fmt(q(upd, 0.9)), fmt(q(upd, 0.99)), fmt(max(upd))),
            ("  draw + check pair", fmt(statistics.median(prop)), fmt(q(prop, 0.9)), fmt(q(prop, 0.99)),
             fmt(max(prop)))]
    print(f"{len(lat)} feedbacks over {SESSIONS} simulated Group-2 sessions of {TRIALS} trials")
    print(table(rows, ("step", "median", "p90", "p99", "max")))
    print(f"redrawn candidates per pair: mean {np.mean(redraws):.2f}, max {max(redraws)}; "
          f"target: median feedback -> pair under 5 ms")
    results.update({"feedback_to_pair_median_ms": statistics.median(lat) * 1e3,
                    "feedback_to_pair_p90_ms": q(lat, 0.9) * 1e3, "feedback_to_pair_p99_ms": q(lat, 0.99) * 1e3,
                    "feedback_to_pair_max_ms": max(lat) * 1e3, "update_median_ms": statistics.median(upd) * 1e3,
                    "propose_median_ms": statistics.median(prop) * 1e3,
                    "redraws_mean": float(np.mean(redraws)), "n": len(lat)})


if __name__ == "__main__":
    r: dict = {}
    main(r)
