"""``start_study``: the experimenter's start dialog, then the study stack for what was chosen.

Shows :class:`jaco_teach.gui.start_dialog.StartDialog` (participant id, group, language, arm, screens;
an id with a journal is offered for resuming or refused) and then replaces itself with
``roslaunch jaco_teach study.launch participant:=... group:=... lang:=... sim:=... participant_screen:=...
experimenter_screen:=... fullscreen:=...``. ``--dry-run`` prints that command instead.
"""
from __future__ import annotations

import argparse
import os
import shlex
import sys
from typing import List, Optional


def main(argv: Optional[List[str]] = None) -> int:
    """Command line: ``start_study [--journal-dir DIR] [--sim] [--lang de|en] [--dry-run]``."""
    from jaco_teach.study.settings import load_study_settings
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--journal-dir", default="", help="folder of the journals (default: config/study.yaml's)")
    ap.add_argument("--sim", action="store_true", help="preselect the simulated arm")
    ap.add_argument("--lang", default="de", choices=("de", "en"), help="language of the dialog itself")
    ap.add_argument("--dry-run", action="store_true", help="print the roslaunch command instead of running it")
    args = ap.parse_args(argv)
    jdir = args.journal_dir or str(load_study_settings().journal_root())

    from jaco_teach.gui.app import application, set_language
    from jaco_teach.gui.start_dialog import StartDialog, launch_args
    app = application()
    translator = set_language(app, args.lang)  # noqa: F841 (must stay alive)
    dialog = StartDialog(jdir, sim=args.sim)
    if dialog.exec_() != dialog.Accepted:
        print("start_study: cancelled", file=sys.stderr)
        return 1
    cmd = ["roslaunch", "jaco_teach", "study.launch", *launch_args(dialog.choice())]
    if args.journal_dir:
        cmd.append(f"journal_dir:={args.journal_dir}")
    print(" ".join(shlex.quote(c) for c in cmd), flush=True)
    if args.dry_run:
        return 0
    os.execvp(cmd[0], cmd)
    return 0   # not reached


if __name__ == "__main__":
    sys.exit(main())
