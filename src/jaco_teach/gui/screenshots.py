"""Pictures of the participant window (both groups) and the experimenter panel, German and English.

Rendered offscreen from the real widgets against the in-process fake teach client, in a
representative moment of a session (trial 7 of 40, awaiting feedback, movement 1 hearted).
``scripts/gui_screenshots [OUT_DIR]`` writes them (default ``docs/screenshots/``).
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import List, Optional

from jaco_teach.config import package_path


def render(out_dir: Path) -> List[Path]:
    """Write participant_g{1,2}_{de,en}.png, participant_g2_{de,en}_playing.png (movement 1 being
    shown, speed clamped) and experimenter_{de,en}.png into ``out_dir``; return the paths."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PyQt5.QtWidgets import QApplication

    from jaco_teach.study.interface import FakeTeachClient, Outcome, Phase

    from .app import application, set_language
    from .experimenter import ExperimenterPanel
    from .participant import ParticipantWindow

    app = application()
    out_dir.mkdir(parents=True, exist_ok=True)
    written: List[Path] = []

    def shoot(widget, name: str) -> None:
        app.processEvents()
        path = out_dir / name
        widget.grab().save(str(path))
        written.append(path)
        widget.close()
    for lang in ("de", "en"):
        set_language(app, lang)
        for group in (1, 2):
            fake = FakeTeachClient(participant="P07", group=group, lang=lang)
            fake.start_session()
            fake.set_state(trial=7, pair_id=6, n_fallbacks=1 if group == 2 else 0, exploration=2, speed=1.2)
            w = ParticipantWindow(fake, group)
            w.show()
            app.processEvents()
            w.panels[0].heart.click()
            if group == 2:
                w.panels[0].marks["guidance"].click()
                w.panels[1].marks["correction"].click()
            w.runner.wait(3000)
            shoot(w, f"participant_g{group}_{lang}.png")
        # While the arm shows movement 1, with a speed slowed at a joint limit: everything disabled, the
        # note shown (the learner's wording, which the window translates).
        fake = FakeTeachClient(participant="P07", group=2, lang=lang)
        fake.start_session()
        fake.set_state(trial=7, pair_id=6, phase=Phase.EXECUTING_1, playing=1, speed=1.8,
                       speed_note="movement 1: speed 1.80 slowed at the velocity limits for 31 % of the "
                                  "movement (mostly joint 2): 1.52 on average")
        w = ParticipantWindow(fake, 2)
        w.show()
        shoot(w, f"participant_g2_{lang}_playing.png")
        fake = FakeTeachClient(participant="P07", group=2, lang=lang)
        fake.start_session()
        fake.set_state(trial=7, pair_id=6, hits=2, phase=Phase.EXECUTING_2, playing=2,
                       outcomes=(Outcome(False, 0.184, (1.31, 0.12), "sim"), None),
                       journal_path="/home/lab/jaco_teach/journals/P07.jsonl")
        p = ExperimenterPanel(fake, confirm=lambda q: False)
        p.resize(1100, p.sizeHint().height())
        p.show()
        shoot(p, f"experimenter_{lang}.png")
    set_language(app, "de")
    QApplication.processEvents()
    return written


def main(argv: Optional[List[str]] = None) -> int:
    """Command line: ``gui_screenshots [--out DIR]``; prints the files written."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=package_path("docs", "screenshots"),
                    help="folder for the PNGs (default: docs/screenshots in the package)")
    args = ap.parse_args(argv)
    for p in render(args.out):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
