"""Pictures of every state of the participant window (both groups) and of the experimenter panel, in
German and English, at 1366x768 and 1920x1080.

Rendered offscreen from the real widgets against the in-process fake teach client, each window fitted
to the screen size as ``gui.app`` fits it (``fit_to``). Every picture is checked with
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
NOTE = ("movement 1: speed 1.80 slowed at the velocity limits for 31 % of the movement (mostly joint 2): 1.52 on "
        "average")
STATES = ("instructions", "playing", "feedback", "notices", "demonstration_not_used", "paused", "end")
"""The participant window's states pictured (Group 1 has no demonstration)."""


def states_of(group: int) -> Tuple[str, ...]:
    """The states pictured for ``group``."""
    return tuple(s for s in STATES if group == 2 or s != "demonstration_not_used")


class LayoutError(RuntimeError):
    """A window to be pictured has overlapping, cut or squeezed controls."""


def _participant_state(fake, w, state: str, group: int) -> None:
    """Put ``w`` (and its fake client) into ``state``."""
    from jaco_teach.study.interface import Phase
    base = dict(trial=7, pair_id=6, n_fallbacks=1 if group == 2 else 0, exploration=2, speed=1.2,
                speed_note="", speed_effective=1.2, marks_missing=(), playing=0, waiting_for_arm=False)
    if state == "instructions":
        fake.set_state(**dict(base, phase=Phase.IDLE, trial=0, pair_id=-1))
    elif state == "playing":
        fake.set_state(**dict(base, phase=Phase.EXECUTING_1, playing=1, speed=1.8, speed_note=NOTE,
                              speed_effective=1.52))
    elif state in ("feedback", "notices", "demonstration_not_used"):
        fake.set_state(**dict(base, phase=Phase.AWAITING_FEEDBACK,
                              **({"speed": 1.8, "speed_note": NOTE, "speed_effective": 1.52,
                                  "marks_missing": (2,)} if state == "notices" else {})))
        w.panels[0].heart.click()
        if group == 2:
            w.panels[0].marks["guidance"].click()
            w.panels[1].marks["correction"].click()
        w.runner.wait(3000)
        if state == "notices":
            w._set_speed(5.0 if group == 2 else 1.2)    # refused (out of range / group 1): a refusal shown
        if state == "demonstration_not_used":
            from jaco_teach.study.interface import Reply
            w._show_reply("stop_demonstration", Reply.accept(
                "demonstration stopped but not used: a recording needs at least 3 samples, got 1"), None)
    elif state == "paused":
        fake.set_state(**dict(base, phase=Phase.PAUSED))
    elif state == "end":
        fake.set_state(**dict(base, phase=Phase.FINISHED, trial=40))
    w.runner.wait(3000)


def render(out_dir: Path, sizes: Tuple[Tuple[int, int], ...] = SIZES,
           progress: Optional[Callable[[str], None]] = None) -> List[Path]:
    """Write every picture into ``out_dir`` (and ``out_dir/states``); return the paths. Raises
    :class:`LayoutError` when a window's geometry has a problem."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PyQt5.QtCore import QSize
    from PyQt5.QtWidgets import QApplication

    from jaco_teach.study.interface import FakeTeachClient, Outcome, Phase

    from .app import application, set_language
    from .experimenter import ExperimenterPanel
    from .fit import layout_problems, settle
    from .participant import ParticipantWindow
    from .start_dialog import StartDialog

    app = application()
    states_dir = out_dir / "states"
    states_dir.mkdir(parents=True, exist_ok=True)
    written: List[Path] = []
    overview: Dict[str, str] = {}

    def shoot(widget, path: Path, scroll_ok: bool = False, must_see=(), scale: float = 1.0) -> None:
        app.processEvents()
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
                    fake = FakeTeachClient(participant="P07", group=group, lang=lang)
                    fake.start_session()
                    w = ParticipantWindow(fake, group)
                    w.show()
                    scale = w.fit_to(size)
                    _participant_state(fake, w, state, group)
                    path = states_dir / f"participant_g{group}_{lang}_{tag}_{state}.png"
                    shoot(w, path, scroll_ok=ht < 700, must_see=[w.submit], scale=scale)
                    if (wd, ht) == (1366, 768) and state in ("feedback", "playing"):
                        overview[str(path)] = (f"participant_g{group}_{lang}.png" if state == "feedback"
                                               else f"participant_g{group}_{lang}_playing.png")
                    w.close()
            fake = FakeTeachClient(participant="P07", group=2, lang=lang)
            fake.start_session()
            fake.set_state(trial=7, pair_id=6, hits=2, phase=Phase.EXECUTING_2, playing=2, shown=(True, False),
                           outcomes=(Outcome(False, 0.184, (1.31, 0.12), "sim"), None), speed=1.8, speed_note=NOTE,
                           marks=((True, False), (False, False), (False, True), (False, False), (True, True),
                                  (False, False), (None, None)),
                           journal_path="/home/lab/.ros/jaco_teach/journals/P07.jsonl")
            p = ExperimenterPanel(fake, confirm=lambda q: False)
            p.show()
            scale = p.fit_to(size)
            p.select_past(5, 1)
            p._log(p.tr("{call}: {message}").format(call=p.tr("Start"), message=p.tr("Sitzung gestartet")))
            path = states_dir / f"experimenter_{lang}_{tag}.png"
            shoot(p, path, scroll_ok=True, must_see=[p.estop, p.start, p.pause, p.stop, *p.hit_buttons], scale=scale)
            if (wd, ht) == (1366, 768):
                overview[str(path)] = f"experimenter_{lang}.png"
            p.close()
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
