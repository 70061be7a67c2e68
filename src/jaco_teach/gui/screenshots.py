"""Pictures of every state of the participant window (both groups) and of the experimenter panel, in
German and English, at 1366x768 and 1920x1080.

Rendered offscreen from the real widgets against a real session in this process (study/desk.py: the
real learner, the kinematic arm on a simulated clock), driven into each state through the teach
interface, each window fitted to the screen size as ``gui.app`` fits it (``fit_to``). Every picture is checked with
``gui.fit.layout_problems`` before it is written; a picture with overlapping or cut controls is an
error, not a file. ``scripts/gui_screenshots [--out DIR]`` writes them (default ``docs/screenshots/``):
``states/participant_g{1,2}_{de,en}_{WxH}_{state}.png``, ``states/experimenter_{de,en}_{WxH}.png``,
``states/start_dialog_{de,en}.png`` and
the overview pictures the README shows (``participant_g{1,2}_{de,en}.png``, ``..._playing.png``,
``experimenter_{de,en}.png``, at 1366x768).
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path
from typing import Callable, Dict, List, Optional, Tuple

from jaco_teach.config import package_path

SIZES: Tuple[Tuple[int, int], ...] = ((1366, 768), (1920, 1080))
STATES = ("instructions", "playing", "feedback", "notices", "demonstration_not_used", "paused", "end")
"""The participant window's states pictured (Group 1 has no demonstration)."""


def states_of(group: int) -> Tuple[str, ...]:
    """The states pictured for ``group``."""
    return tuple(s for s in STATES if group == 2 or s != "demonstration_not_used")


class LayoutError(RuntimeError):
    """A window to be pictured has overlapping, cut or squeezed controls."""


SHORT_RECORDING = ((0.0,), ((0.0,) * 6,))
"""A demonstration of one sample, t (1,) s and q (1, 6) rad: the learner does not use it."""


def participant_desk(journal_dir, group: int, state: str, lang: str = "de"):
    """The desk session the participant window is pictured against in ``state``: participant P07 of
    ``group``, the real learner, hand marks. For "notices" the submit waits for the marks (as with the
    real arm); Group 1, which has no slider, runs "playing" and "notices" at a default speed of 1.8
    (the experimenter's setting), so that its window shows the speed sentence too."""
    from jaco_teach.study.desk import desk_session, real_learners
    fast = {"speed_default": 1.8} if group == 1 and state in ("playing", "notices") else {}
    return desk_session(journal_dir, participant="P07", group=group, lang=lang, learners=real_learners(),
                        submit_waits_for_marks=state == "notices", **fast)


def settle_window(w, desk, timeout: float = 10.0) -> None:
    """Process Qt events until ``w`` (a participant window or the experimenter panel) shows the
    session's state now, its calls are done and its layout is at rest (wall s ``timeout``,
    TimeoutError otherwise)."""
    import time

    from PyQt5.QtWidgets import QApplication

    from .fit import settle
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        QApplication.processEvents()
        if w.runner.pending == 0 and w.state == desk.state():
            settle(w)            # the new state's texts take more than one layout pass
            return
        time.sleep(0.005)
    raise TimeoutError(f"the window did not catch up with the session ({desk.state().phase.value})")


def _participant_state(desk, w, state: str, group: int) -> None:
    """Drive ``desk`` (the :func:`participant_desk` of ``state``, not started yet) and its window ``w``
    into ``state``: trial 7 (a fallback saved in trial 1 for Group 2, whose speed is 1.2), or the
    instructions."""
    import numpy as np
    if state == "instructions":
        settle_window(w, desk)
        return
    s = desk.session
    desk.start()
    if group == 2:
        s.mark_hit(1, True)
        s.mark_hit(2, False)
        assert s.submit_feedback("first", save_fallback=(True, False)).ok
        desk.awaiting(2)
        assert s.set_speed(1.2).ok
    desk.to_trial(6, preference="none")
    s.mark_hit(1, False)
    s.mark_hit(2, False)
    if group == 2 and state in ("playing", "notices"):
        assert s.set_speed(1.8).ok             # the real learner slows the movements at the joints' limits
    if state == "playing":
        desk.arm.hold()                        # the arm shows movement 1 of trial 7
        assert s.submit_feedback("none").ok
        desk.playing(1)
        settle_window(w, desk)
        return
    assert s.submit_feedback("none").ok
    desk.awaiting(7)
    if state in ("feedback", "notices", "demonstration_not_used"):
        s.mark_hit(1, False)
        if state != "notices":
            s.mark_hit(2, True)                # "notices": the submit waits for the mark of movement 2
        settle_window(w, desk)
        w.panels[0].heart.click()
        if group == 2:
            w.panels[0].marks["guidance"].click()
            w.panels[1].marks["correction"].click()
        w.runner.wait(3000)
        if state == "notices":
            w._set_speed(5.0 if group == 2 else 1.2)    # refused (out of range / group 1): a refusal shown
        if state == "demonstration_not_used":
            desk.arm.demo_recording = (np.asarray(SHORT_RECORDING[0]), np.asarray(SHORT_RECORDING[1]))
            w._demonstration_clicked()                   # start ...
            w.runner.wait(3000)
            desk.wait(lambda st: st.phase.value == "demonstrating")
            settle_window(w, desk)
            w._demonstration_clicked()                   # ... and stop: the learner declines the recording
            w.runner.wait(3000)
    elif state == "paused":
        assert s.pause_session().ok
    elif state == "end":
        assert s.stop_session().ok
    settle_window(w, desk)


def experimenter_desk(journal_dir, lang: str = "de"):
    """The desk session the experimenter panel is pictured against (Group 2, the simulation judges)."""
    from jaco_teach.study.desk import ScriptedJudge, desk_session, real_learners
    from jaco_teach.study.interface import Outcome
    hit, miss = Outcome(True, 0.0, (1.0, 0.2), "sim"), Outcome(False, 0.25, (1.2, 0.05), "sim")
    marks = ((True, False), (False, False), (False, True), (False, False), (True, True), (False, False))
    script = [hit if m else miss for pair in marks for m in pair] + [Outcome(False, 0.184, (1.31, 0.12), "sim")]
    return desk_session(journal_dir, participant="P07", group=2, lang=lang, learners=real_learners(),
                        judge=ScriptedJudge(script, then=miss))


def _experimenter_state(desk, panel) -> None:
    """Trial 7 of ``desk`` (an :func:`experimenter_desk`), started from ``panel``: movement 1 judged,
    movement 2 moving at 1.8."""
    s = desk.session
    panel._call("start_session", desk.client.start_session)
    panel.runner.wait(3000)
    desk.awaiting(1)
    desk.to_trial(6, preference="second")
    assert s.set_speed(1.8).ok
    desk.arm.hold()
    assert s.submit_feedback("none").ok
    desk.playing(1)
    desk.arm.release()
    desk.playing(2)


def render(out_dir: Path, sizes: Tuple[Tuple[int, int], ...] = SIZES,
           progress: Optional[Callable[[str], None]] = None) -> List[Path]:
    """Write every picture into ``out_dir`` (and ``out_dir/states``); return the paths. Raises
    :class:`LayoutError` when a window's geometry has a problem."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PyQt5.QtCore import QSize
    from PyQt5.QtWidgets import QApplication

    from .app import application, set_language
    from .experimenter import ExperimenterPanel
    from .fit import layout_problems, settle
    from .participant import ParticipantWindow
    from .start_dialog import StartDialog

    app = application()
    tmp = tempfile.TemporaryDirectory(prefix="jaco_teach_shots_")
    journals = Path(tmp.name) / "journals"      # the desk sessions' journals, removed after
    states_dir = out_dir / "states"
    states_dir.mkdir(parents=True, exist_ok=True)
    written: List[Path] = []
    overview: Dict[str, str] = {}

    def shoot(widget, path: Path, scroll_ok: bool = False, must_see=(), scale: float = 1.0) -> None:
        settle(widget)
        found = layout_problems(widget, scroll_ok=scroll_ok, must_see=must_see)
        if found:
            raise LayoutError(f"{path.name}: " + "; ".join(found[:5]))
        widget.grab().save(str(path))
        written.append(path)
        if progress is not None:
            progress(f"{path} (text scale {scale:g})")

    for lang in ("de", "en"):
        set_language(app, lang)
        for (wd, ht) in sizes:
            size = QSize(wd, ht)
            tag = f"{wd}x{ht}"
            for group in (1, 2):
                for state in states_of(group):
                    desk = participant_desk(journals / f"g{group}_{state}_{lang}_{tag}", group, state, lang)
                    try:
                        w = ParticipantWindow(desk.client, group)
                        w.show()
                        settle_window(w, desk)            # fitted with the session's state in, as in the lab
                        scale = w.fit_to(size)
                        _participant_state(desk, w, state, group)
                        path = states_dir / f"participant_g{group}_{lang}_{tag}_{state}.png"
                        shoot(w, path, scroll_ok=ht < 700, must_see=[w.submit], scale=scale)
                        if (wd, ht) == (1366, 768) and state in ("feedback", "playing"):
                            overview[str(path)] = (f"participant_g{group}_{lang}.png" if state == "feedback"
                                                   else f"participant_g{group}_{lang}_playing.png")
                        w.close()
                    finally:
                        desk.close()
            desk = experimenter_desk(journals / f"experimenter_{lang}_{tag}", lang)
            try:
                p = ExperimenterPanel(desk.client, confirm=lambda q: False)
                p.show()
                settle_window(p, desk)
                scale = p.fit_to(size)
                _experimenter_state(desk, p)
                settle_window(p, desk)
                p.select_past(5, 1)
                path = states_dir / f"experimenter_{lang}_{tag}.png"
                shoot(p, path, scroll_ok=True, must_see=[p.estop, p.start, p.pause, p.stop, *p.hit_buttons],
                      scale=scale)
                if (wd, ht) == (1366, 768):
                    overview[str(path)] = f"experimenter_{lang}.png"
                p.close()
            finally:
                desk.close()
        # the start dialog, with an id that breaks the rule (the message says why)
        d = StartDialog(tempfile.mkdtemp(prefix="jaco_teach_shots_"))
        d.pid.setText("P07 ")
        d.show()
        settle(d)
        shoot(d, states_dir / f"start_dialog_{lang}.png")
        d.close()
    for src, name in overview.items():
        dst = out_dir / name
        dst.write_bytes(Path(src).read_bytes())
        written.append(dst)
    set_language(app, "de")
    QApplication.processEvents()
    tmp.cleanup()
    return written


def main(argv: Optional[List[str]] = None) -> int:
    """Command line: ``gui_screenshots [--out DIR]``; prints the files written."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=package_path("docs", "screenshots"),
                    help="folder for the PNGs (default: docs/screenshots in the package)")
    ap.add_argument("--size", action="append", default=None, metavar="WxH",
                    help="screen size to fit (repeatable; default 1366x768 and 1920x1080)")
    args = ap.parse_args(argv)
    sizes = SIZES
    if args.size:
        try:
            sizes = tuple(tuple(int(v) for v in s.lower().split("x")) for s in args.size)
            if any(len(s) != 2 or min(s) < 200 for s in sizes):
                raise ValueError
        except ValueError:
            ap.error(f"--size must be WIDTHxHEIGHT in px (at least 200 each), got {args.size}")
    try:
        render(args.out, sizes=sizes, progress=print)
    except LayoutError as exc:
        print(f"gui_screenshots: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
