"""German by default, English through Qt's translation system (.ts -> .qm)."""
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from jaco_teach.gui import i18n
from jaco_teach.gui.app import set_language
from jaco_teach.gui.experimenter import ExperimenterPanel
from jaco_teach.study.interface import Group

GUI_DIR = Path(i18n.__file__).parent
TS = GUI_DIR / "translations" / "jaco_teach_en.ts"


def test_english_loads_and_changes_labels_then_back_to_german(qtbot, qapp, desks, participant):
    w = participant(desks(group=2).client, Group.META_MODALITIES)
    assert w.panels[0].title.text() == "Bewegung 1" and w.submit.text() == "Absenden"
    translator = set_language(qapp, "en")
    assert translator is not None
    qtbot.waitUntil(lambda: w.submit.text() == "Submit")
    assert w.panels[0].title.text() == "Movement 1"
    assert w.panels[1].heart.text() == "\u2661 I like it"
    assert w.panels[0].marks["guidance"].text() == "Guidance: more like this"
    assert w.central.exploration_title.text() == "Exploration"
    assert w.central.speed_value.text() == "1.00 × normal speed"
    assert w.load_fallback.text() == "Load fallback"
    assert w.demonstration.text() == "Start demonstration"
    assert w.trial_label.text() == "Trial 1 of 40"
    assert w.status_label.text() == "Mark none, one or both movements with ♥, then “Submit”."
    set_language(qapp, "de")
    qtbot.waitUntil(lambda: w.submit.text() == "Absenden")
    assert w.trial_label.text() == "Durchgang 1 von 40"
    assert w.central.speed_value.text() == "1,00 × Normaltempo"


def test_experimenter_panel_in_english(qtbot, qapp, desks):
    set_language(qapp, "en")
    panel = ExperimenterPanel(desks(group=1).client, confirm=lambda q: True)
    qtbot.addWidget(panel)
    qtbot.waitUntil(lambda: panel.state is not None)
    assert panel.estop.text() == "EMERGENCY STOP (Esc)"
    assert panel.phase_value.text() == "Trial 1 of 40: awaiting feedback"
    assert panel.group_value.text() == "1 (preference only)"


def test_unknown_language_is_refused(qapp):
    with pytest.raises(i18n.TranslationError, match="unknown language 'fr'"):
        set_language(qapp, "fr")


def test_built_qm_in_devel_folder_is_preferred(tmp_path, monkeypatch):
    qm = i18n.compile_ts("en", tmp_path)
    assert qm.stat().st_size > 0
    monkeypatch.setenv("JACO_TEACH_QM_DIR", str(tmp_path))
    assert i18n.find_qm("en") == qm
    assert i18n.qm_path("en") == qm


def test_find_qm_looks_in_the_package_path_folders(tmp_path):
    d = tmp_path / "gui" / "translations"
    d.mkdir(parents=True)
    assert i18n.find_qm("en", [d]) is None
    (d / "jaco_teach_en.qm").write_bytes(b"")        # an empty file is not a translation
    assert i18n.find_qm("en", [d]) is None


def test_missing_ts_is_a_clear_error():
    with pytest.raises(i18n.TranslationError, match="no translation source for language 'xx'"):
        i18n.compile_ts("xx")


def _messages(ts_path):
    root = ET.parse(ts_path).getroot()
    out = {}
    for ctx in root.iter("context"):
        name = ctx.find("name").text
        for m in ctx.iter("message"):
            tr = m.find("translation")
            out[(name, m.find("source").text)] = (tr.text or "", tr.get("type"))
    return out


def test_ts_holds_every_string_of_the_code_translated(tmp_path):
    """pylupdate5 over the GUI sources finds no string the committed .ts lacks or leaves unfinished."""
    if shutil.which("pylupdate5") is None:
        pytest.skip("pylupdate5 (pyqt5-dev-tools) not installed")
    fresh = tmp_path / "fresh.ts"
    sources = sorted(str(p) for p in GUI_DIR.glob("*.py"))
    subprocess.run(["pylupdate5", "-noobsolete", *sources, "-ts", str(fresh)], check=True,
                   capture_output=True, env={"LC_ALL": "C.UTF-8", "PATH": "/usr/bin:/bin"})
    extracted = set(_messages(fresh))
    committed = _messages(TS)
    assert extracted - set(committed) == set(), "strings missing from jaco_teach_en.ts"
    assert set(committed) - extracted == set(), "obsolete strings in jaco_teach_en.ts"
    unfinished = [k for k, (text, kind) in committed.items() if not text or kind in ("unfinished", "obsolete")]
    assert unfinished == []
    # Placeholders survive translation ({n}, {k}, ... are filled with str.format).
    import re
    for (ctx, src), (text, _) in committed.items():
        assert sorted(re.findall(r"\{\w+\}", src)) == sorted(re.findall(r"\{\w+\}", text)), (ctx, src)
