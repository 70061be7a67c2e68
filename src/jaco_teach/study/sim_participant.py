"""The simulated participant's loop over the teach interface: one loop for every session it plays.

A :class:`~jaco_teach.task.participants.SimulatedParticipant` sits in front of a
:class:`~jaco_teach.study.interface.TeachClient` (the ROS client of ``scripts/demo`` and
``scripts/kill_restart_check``, or :class:`~jaco_teach.study.local_client.LocalTeachClient` over an
in-process Session): it waits for each pair to be shown, sees where each ball went (the session's
``Outcome``), and answers with the controls the participant's rules pick, through the same commands
the GUI sends. The experimenter's part is played as in the lab: a paused session is resumed once the
arm is back, and a pair the arm failed twice is shown slower.

Order of one trial, as the session's phase rules require (``interface.allowed_controls``): a fallback
decided on the previous trial is loaded first (the session replaces the pair shown), then speed and
exploration are set while the pair awaits feedback, then the feedback is submitted.

A teach node that dies and comes back resumed from its journal is handled as the lab would: the
participant answers the trial again with the answer already given, so the learner sees the same
feedback as in an uninterrupted run. ROS-free: the client's transport failures are recognised by the
words of its replies (:func:`transport_failure`).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable, Dict, List, Optional, Protocol, Sequence, Tuple

import numpy as np

from .interface import Outcome, Phase, Reply


class Hand(Protocol):
    """What a simulated participant standing at a simulated arm has beyond the screen (optional; the
    demo over ROS has none): how fast each movement of the pair shown ran, and a hand to demonstrate
    with. Without one, the participant is told no applied speeds and skips demonstrations."""

    def applied(self) -> Tuple[float, float]:
        """The speed factors the two movements just shown ran at (lower than the slider's where the
        joints' limits slowed them)."""

    def seen(self, perceived: Sequence[Any]) -> None:
        """The participant's ``Seen`` of the two movements just answered (it keeps the best one)."""

    def put_recording(self) -> bool:
        """Put a demonstration of the best movement seen so far on the arm (the next
        ``start_demonstration`` records it); False when there is none to show yet."""


class Restarted(Exception):
    """The session went away mid-trial (a killed teach node) and came back resumed from its journal."""


def transport_failure(reply: Reply) -> bool:
    """True when ``reply`` says the call never reached a live session or lost its answer (the ROS
    client's words); a local client never fails this way."""
    return (not reply.ok) and ("not reachable" in reply.message or "failed:" in reply.message)


def as_seen(outcome: Outcome, task: Any) -> Outcome:
    """``outcome`` with what the participant sees of the ball filled in where it is unknown (a hand
    mark, or an outcome that came over ROS, whose message carries hit, distance, rest and contact):
    ``rest`` (x, y) m in the base frame (the ball's start when unknown), ``rest_distance`` m to the
    hole's centre, ``distance`` (the rest distance when unknown) and ``contact`` (True when unknown).
    An outcome from the judge in this process already holds them all and comes back as it is."""
    if outcome.rest is not None and outcome.rest_distance is not None and outcome.distance is not None \
            and outcome.contact is not None:
        return outcome
    hole = np.asarray(task.hole, float)
    rest = np.asarray(outcome.rest if outcome.rest is not None else task.ball, float)
    rd = float(np.hypot(*(rest - hole)))
    return dataclasses.replace(
        outcome, contact=bool(outcome.contact) if outcome.contact is not None else True,
        distance=float(outcome.distance) if outcome.distance is not None else rd,
        rest=(float(rest[0]), float(rest[1])), rest_distance=rd)


def _fmt_dist(o: Optional[Outcome]) -> str:
    if o is None or o.distance is None:
        return "  -  "
    return f"{o.distance:.3f}"


def play_session(client: Any, person: Any, task: Any, n_trials: int, trial_timeout: float,
                 out: Callable[[str], None] = print, hand: Optional[Hand] = None) -> dict:
    """Play ``person`` (a SimulatedParticipant) through ``client`` (a TeachClient with ``wait_for``)
    for ``n_trials`` trials, from ``start_session`` to the finished session.

    ``task``: the TaskConfig whose hole and ball the outcomes are read against. ``trial_timeout``: wall
    s any one wait may take before TimeoutError. ``out``: one line per trial (and the experimenter's
    steps). ``hand``: see :class:`Hand`; without one, demonstrations are skipped and counted. A
    fallback load or a demonstration the participant decides on a trial is done at the start of the
    next one (the session replaces the pair shown; a demonstration the learner refuses keeps it).

    Returns ``rows`` (per trial: preference, hit, each movement's hit, distances m, rest (x, y) m and
    contact, the participant's perceived scores m and the applied speeds it was told (None without a
    hand), the controls used as text and ``uses`` counted as docs/analysis.md counts them (a fallback
    load or demonstration in the trial it is done in), the speed and exploration after the answer),
    ``usage`` (counts per modality, plus arm resumes, refused controls, restarts), ``hits``, ``trials_with_hit``, the first
    hit's movement and trial (None if never) and ``best_distance`` m.
    """
    usage = {k: 0 for k in ("guidance", "correction", "save_fallback", "load_fallback", "speed",
                            "exploration", "demonstration", "demonstration_refused", "demonstration_skipped",
                            "proposal_failed", "arm_resumes", "refused", "restarts")}
    hits_m: List[bool] = []
    rows: List[dict] = []
    answers: Dict[int, Tuple[Any, Tuple[Outcome, Outcome]]] = {}   # given once, reused after a restart
    seen_as: Dict[int, Tuple[Tuple[float, ...], Optional[Tuple[float, float]]]] = {}  # perceived scores, applied speeds

    def checked(reply: Reply) -> Reply:
        if transport_failure(reply):
            raise Restarted(reply.message)
        return reply

    def await_trial(k: int, any_later: bool = False):
        failures = 0
        for _ in range(8):
            st = client.wait_for(lambda st: (st.phase == Phase.AWAITING_FEEDBACK
                                             and (st.trial == k or (any_later and st.trial > k)))
                                 or st.phase in (Phase.PAUSED, Phase.FINISHED), trial_timeout)
            if st.phase == Phase.AWAITING_FEEDBACK:
                return st
            if st.phase == Phase.FINISHED:
                if any_later:
                    return st
                raise RuntimeError(f"session finished early, at trial {st.trial}: {st.last_message}")
            if st.pair_id < 0 and "no safe movement pair" in (st.last_error or "") and not st.waiting_for_arm:
                # No safe pair at this speed: the experimenter sets the slider back to 1.0 (the
                # participant sees it there) and resumes; a changed slider counts with the last trial.
                usage["proposal_failed"] += 1
                changed = abs(st.speed - 1.0) > 1e-9
                r = checked(client.set_speed(1.0))
                person.speed = 1.0
                if r.ok and changed and rows and rows[-1]["uses"] is not None:
                    rows[-1]["uses"]["speed"] += 1
                    usage["speed"] += 1
                out(f"            {st.last_error}; experimenter: speed 1.00, resume")
                r = client.start_session()
                if not r.ok and not transport_failure(r):
                    raise RuntimeError(f"cannot resume: {r.message}")
                client.wait_for(lambda s: s.phase != Phase.PAUSED, trial_timeout)
                continue
            # A paused session (an arm failure, or a session resumed from its journal): resume as the
            # experimenter would, once the session says the arm is back (or gave up waiting for it)
            out(f"            {st.last_error or st.last_message or 'paused'}; resuming once the arm is back")
            st = client.wait_for(lambda s: not s.waiting_for_arm, trial_timeout)
            usage["arm_resumes"] += 1
            failures += 1
            if failures >= 2 and st.speed - 0.2 >= st.speed_min and not st.resumed:
                # The experimenter's rule: a pair the arm failed twice is shown slower (the fake arm,
                # like the real one, cannot follow every swing the velocity check lets through).
                r = client.set_speed(round(st.speed - 0.2, 6))
                out(f"            experimenter: speed {st.speed - 0.2:.2f} ({'ok' if r.ok else r.message})")
            r = client.start_session()
            if not r.ok and not transport_failure(r):
                raise RuntimeError(f"cannot resume: {r.message}")
            client.wait_for(lambda s: s.phase != Phase.PAUSED, trial_timeout)
        raise RuntimeError(f"trial {k}: the arm failed repeatedly")

    def play(k: int, st, nxt: str) -> str:
        """One trial from its pair awaiting feedback; ``nxt`` what the previous trial decided to do
        first ('', 'load_fallback', 'demonstrate'); returns what this one decides."""
        used: List[str] = []
        uses = {"guidance": 0, "correction": 0, "save_fallback": 0, "speed": 0, "exploration": 0,
                "load_fallback": 0, "demonstration": 0}
        if nxt == "demonstrate" and hand is not None and hand.put_recording():
            r = checked(client.start_demonstration())
            if r.ok:
                r = checked(client.stop_demonstration())
            if not r.ok:
                usage["refused"] += 1
            else:
                taken = client.wait_for(lambda s: s.phase != Phase.DEMONSTRATING, trial_timeout)
                used_it = taken.pair_id != st.pair_id or taken.phase != Phase.AWAITING_FEEDBACK
                usage["demonstration" if used_it else "demonstration_refused"] += 1
                uses["demonstration"] = 1    # given, whether the learner took it or not
                used.append("demonstration" if used_it else "demonstration (not used)")
                st = await_trial(k)
        if nxt == "load_fallback":
            r = checked(client.load_fallback())
            if r.ok:
                usage["load_fallback"] += 1
                uses["load_fallback"] = 1
                used.append("load_fallback")
                client.wait_for(lambda s, pid=st.pair_id: s.pair_id != pid or s.phase != Phase.AWAITING_FEEDBACK,
                                trial_timeout)
                st = await_trial(k)
            else:
                usage["refused"] += 1
        if k not in answers:
            outs = [as_seen(o, task) if o is not None else None for o in st.outcomes]
            if any(o is None for o in outs):
                raise RuntimeError(f"trial {k}: the judge gave no outcome: {st.outcomes}")
            applied = hand.applied() if hand is not None else None
            ans, perceived = person.answer((outs[0], outs[1]), k, st.n_fallbacks > 0, applied=applied)
            if hand is not None:
                hand.seen(perceived)
            answers[k] = (ans, st.outcomes)
            seen_as[k] = (tuple(float(x.score) for x in perceived), applied)
        ans, seen = answers[k]
        speed, exploration = st.speed, st.exploration
        if ans.speed is not None and abs(ans.speed - st.speed) > 1e-9:
            r = checked(client.set_speed(ans.speed))
            usage["speed" if r.ok else "refused"] += 1
            if r.ok:
                uses["speed"], speed = 1, float(ans.speed)
            used.append(f"speed {ans.speed:.1f}")
        if ans.exploration is not None and ans.exploration != st.exploration:
            r = checked(client.set_exploration(ans.exploration))
            usage["exploration" if r.ok else "refused"] += 1
            if r.ok:
                uses["exploration"], exploration = 1, int(ans.exploration)
            used.append(f"exploration {ans.exploration}")
        for name, flags in (("guidance", ans.guidance), ("correction", ans.correction),
                            ("save_fallback", ans.save_fallback)):
            if any(flags):
                usage[name] += sum(flags)
                uses[name] = int(sum(flags))
                used.append(f"{name} " + "+".join(str(i + 1) for i in range(2) if flags[i]))
        if ans.demonstrate_best and hand is None:
            usage["demonstration_skipped"] += 1
            used.append("(demonstration skipped: needs a hand on the arm)")
        r = checked(client.submit_feedback(ans.preference, ans.guidance, ans.correction, ans.save_fallback))
        if not r.ok:
            latest = client.wait_for(lambda s: True, trial_timeout)
            if latest.phase == Phase.PAUSED:
                raise Restarted(r.message)   # the node came back paused between our look and our call
            raise RuntimeError(f"trial {k}: feedback refused: {r.message}")
        record(k, ans, seen, st.speed, used, uses, speed, exploration)
        return _next_step(ans)

    def record(k, ans, seen, speed, used, uses=None, speed_after=None, exploration_after=None) -> None:
        o1, o2 = seen
        hits_m.extend([o1.hit, o2.hit])
        hit = "HIT " + "+".join(str(i + 1) for i, o in enumerate((o1, o2)) if o.hit) if (o1.hit or o2.hit) else "miss"
        out(f"trial {k:2d}/{n_trials}  pref {ans.preference:<6s}  {hit:<8s} dist {_fmt_dist(o1)} / {_fmt_dist(o2)} m"
            f"  speed {speed:.2f}  used: {', '.join(used) if used else '-'}")
        rows.append({"trial": k, "preference": ans.preference, "hit": o1.hit or o2.hit,
                     "hits": (bool(o1.hit), bool(o2.hit)), "distance": (o1.distance, o2.distance), "used": used,
                     "rest": (o1.rest, o2.rest), "contact": (o1.contact, o2.contact),
                     "perceived": seen_as.get(k, (None, None))[0], "applied": seen_as.get(k, (None, None))[1],
                     "uses": uses, "speed_after": speed_after, "exploration_after": exploration_after})

    r = client.start_session()
    if not r.ok:
        raise RuntimeError(f"start_session refused: {r.message}")
    nxt = ""
    k = 1
    while k <= n_trials:
        try:
            nxt = play(k, await_trial(k), nxt)
            k += 1
        except Restarted as exc:
            usage["restarts"] += 1
            out(f"            teach node restarted ({exc}); resuming trial {k}")
            st = await_trial(k, any_later=True)
            if st.trial > k or st.phase == Phase.FINISHED:
                # our feedback was journaled before the node went away: the trial is done
                ans, seen = answers[k]
                record(k, ans, seen, st.speed, ["(answered before the restart)"])
                nxt = _next_step(ans)
                k += 1
    client.wait_for(lambda st: st.phase == Phase.FINISHED, trial_timeout)
    first_m = next((i + 1 for i, h in enumerate(hits_m) if h), None)
    first_t = next((r["trial"] for r in rows if r["hit"]), None)
    return {"rows": rows, "usage": usage, "hits": int(sum(hits_m)), "trials_with_hit": sum(r["hit"] for r in rows),
            "first_hit_movement": first_m, "first_hit_trial": first_t,
            "best_distance": min((d for r in rows for d in r["distance"] if d is not None), default=math.nan)}


def _next_step(ans: Any) -> str:
    """What an answer decides to do at the start of the next trial (a fallback load wins)."""
    if ans.load_fallback:
        return "load_fallback"
    return "demonstrate" if ans.demonstrate_best else ""
