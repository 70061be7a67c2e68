"""Choosing the GUI language: German source strings, English through a Qt translation (.qm).

The strings in the code are German, as in the study (all participants were German-speaking), so
German needs no translator at all. English comes from ``translations/jaco_teach_en.ts``, compiled to
``jaco_teach_en.qm`` by the package build (lrelease step in CMake, into the devel space's
``jaco_teach/gui/translations/``). Where no build has run (tests, a plain checkout) the .ts is
compiled with ``lrelease`` into a temporary folder, once per process.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Iterable

from PyQt5.QtCore import QCoreApplication, QTranslator

LANGUAGES = ("de", "en")
"""Languages the GUI speaks; ``de`` is the source language and needs no .qm file."""

TS_DIR = Path(__file__).resolve().parent / "translations"
"""The .ts sources shipped in the source tree."""

_compiled: dict[str, Path] = {}


class TranslationError(RuntimeError):
    """The requested language is unknown or its translation cannot be found or compiled."""


def _candidate_dirs() -> list[Path]:
    """Folders that may hold a built ``jaco_teach_<lang>.qm``, most specific first."""
    dirs: list[Path] = []
    env = os.environ.get("JACO_TEACH_QM_DIR")
    if env:
        dirs.append(Path(env))
    # catkin's generated jaco_teach/__init__.py in the devel space lists both the devel folder and
    # src/jaco_teach in __path__; the lrelease output lands in the devel one.
    import jaco_teach
    for entry in getattr(jaco_teach, "__path__", []):
        dirs.append(Path(entry) / "gui" / "translations")
    return dirs


def find_qm(lang: str, search: Iterable[Path] | None = None) -> Path | None:
    """Return a built ``jaco_teach_<lang>.qm`` from the devel space (or ``search``), or None."""
    name = f"jaco_teach_{lang}.qm"
    for d in (list(search) if search is not None else _candidate_dirs()):
        p = d / name
        if p.is_file() and p.stat().st_size > 0:
            return p
    return None


def compile_ts(lang: str, out_dir: Path | None = None) -> Path:
    """Compile ``translations/jaco_teach_<lang>.ts`` with ``lrelease``; return the .qm path.

    Raises :class:`TranslationError` when the .ts is missing or ``lrelease`` is not installed
    (Debian: qttools5-dev-tools) or fails.
    """
    ts = TS_DIR / f"jaco_teach_{lang}.ts"
    if not ts.is_file():
        raise TranslationError(f"no translation source for language '{lang}': {ts} is missing")
    lrelease = shutil.which("lrelease")
    if lrelease is None:
        raise TranslationError(
            f"language '{lang}' needs {ts.name} compiled, but no built .qm was found and 'lrelease' "
            "is not installed (Debian package qttools5-dev-tools); run 'make build' or install it")
    out = Path(out_dir) if out_dir is not None else Path(tempfile.mkdtemp(prefix="jaco_teach_qm_"))
    qm = out / f"jaco_teach_{lang}.qm"
    proc = subprocess.run([lrelease, "-silent", str(ts), "-qm", str(qm)],
                          capture_output=True, text=True, check=False)
    if proc.returncode != 0 or not qm.is_file():
        raise TranslationError(f"lrelease failed on {ts}: {proc.stderr.strip() or proc.stdout.strip()}")
    return qm


def qm_path(lang: str) -> Path:
    """Path of the compiled translation for ``lang`` (built one if present, else compiled now)."""
    found = find_qm(lang)
    if found is not None:
        return found
    if lang not in _compiled:
        _compiled[lang] = compile_ts(lang)
    return _compiled[lang]


def install_language(app: QCoreApplication, lang: str) -> QTranslator | None:
    """Install the translator for ``lang`` on ``app`` and return it (None for German).

    Keep the returned translator alive as long as the language is in use (Qt does not own it);
    :func:`remove_language` takes it off again. Widgets that implement ``changeEvent`` for
    ``QEvent.LanguageChange`` relabel themselves at once.
    """
    if lang not in LANGUAGES:
        raise TranslationError(f"unknown language '{lang}'; choose one of {list(LANGUAGES)}")
    if lang == "de":
        return None
    path = qm_path(lang)
    translator = QTranslator(app)
    if not translator.load(str(path)):
        raise TranslationError(f"Qt could not load the translation {path}")
    app.installTranslator(translator)
    return translator


def remove_language(app: QCoreApplication, translator: QTranslator | None) -> None:
    """Undo :func:`install_language` (back to the German source strings)."""
    if translator is not None:
        app.removeTranslator(translator)
