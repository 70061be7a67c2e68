"""Keyboard shortcuts that survive relabelling.

``QAbstractButton.setShortcut`` is replaced by the text's mnemonic on every ``setText`` (Qt derives
a shortcut from '&'), and the GUI relabels its buttons all the time (hearts, language changes), so
shortcuts are separate ``QShortcut`` objects that click their button only when it is usable.
"""
from __future__ import annotations

from PyQt5.QtCore import Qt
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import QAbstractButton, QShortcut, QWidget


def bind(button: QAbstractButton, keys: str, window: QWidget | None = None,
         immediate: bool = False) -> QShortcut:
    """Make ``keys`` (e.g. "Ctrl+1") click ``button`` anywhere in its window, if it is enabled.

    The click is animated (the button shows it is pressed for 100 ms, then acts) unless
    ``immediate``, which acts at once (the emergency stop).
    """
    sc = QShortcut(QKeySequence(keys), window or button)
    sc.setContext(Qt.WindowShortcut)

    def fire() -> None:
        if button.isEnabled() and button.isVisible():
            button.setFocus(Qt.ShortcutFocusReason)
            if immediate:
                button.click()
            else:
                button.animateClick()
    sc.activated.connect(fire)
    return sc
