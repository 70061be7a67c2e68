"""The experimenter panel's table of earlier trials: the hit mark in force per trial and movement,
and the two buttons that correct the chosen one (the session journals a ``hit_correction``)."""
from __future__ import annotations

from typing import Optional, Sequence, Tuple

from PyQt5.QtCore import QEvent, Qt, pyqtSignal
from PyQt5.QtWidgets import (QAbstractItemView, QGroupBox, QHBoxLayout, QHeaderView, QLabel, QPushButton,
                             QTableWidget, QTableWidgetItem, QVBoxLayout, QWidget)


class PastMarks(QGroupBox):
    """Table of trials 1..n (the latest on top) with their marks; ``correct(trial, movement, hit)``
    is emitted when a chosen cell is corrected."""

    correct = pyqtSignal(int, int, bool)

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        lay = QVBoxLayout(self)
        self.table = QTableWidget(0, 3, self)
        self.table.setObjectName("past_marks")
        self.table.verticalHeader().setVisible(False)
        self.table.setSelectionMode(QAbstractItemView.SingleSelection)
        self.table.setSelectionBehavior(QAbstractItemView.SelectItems)
        self.table.setEditTriggers(QAbstractItemView.NoEditTriggers)
        self.table.horizontalHeader().setSectionResizeMode(QHeaderView.Stretch)
        self.table.setMinimumHeight(120)
        self.table.itemSelectionChanged.connect(self._selected_changed)
        lay.addWidget(self.table)
        row = QHBoxLayout()
        self.label = QLabel(self)
        self.label.setWordWrap(True)
        self.hit = QPushButton(self)
        self.hit.setObjectName("hit")
        self.miss = QPushButton(self)
        self.miss.setObjectName("miss")
        self.hit.clicked.connect(lambda: self._emit(True))
        self.miss.clicked.connect(lambda: self._emit(False))
        row.addWidget(self.label, 1)
        row.addWidget(self.hit)
        row.addWidget(self.miss)
        lay.addLayout(row)
        self._allowed = False
        self._marks: Sequence[Tuple[Optional[bool], Optional[bool]]] = ()
        self.retranslate()

    def retranslate(self) -> None:
        """Set every text in the current language."""
        self.setTitle(self.tr("Frühere Durchgänge (zum Korrigieren eine Zelle wählen)"))
        self.table.setHorizontalHeaderLabels([self.tr("Durchgang"), self.tr("Bewegung 1"), self.tr("Bewegung 2")])
        self.hit.setText(self.tr("Korrektur: Treffer"))
        self.miss.setText(self.tr("Korrektur: daneben"))
        self.fill(self._marks, self._allowed)

    def changeEvent(self, event: QEvent) -> None:  # noqa: N802
        if event.type() == QEvent.LanguageChange:
            self.retranslate()
        super().changeEvent(event)

    def _word(self, v: Optional[bool]) -> str:
        return "–" if v is None else (self.tr("Treffer") if v else self.tr("Daneben"))

    def fill(self, marks: Sequence[Tuple[Optional[bool], Optional[bool]]], allowed: bool) -> None:
        """Show ``marks`` (index k-1 = trial k: (movement 1, movement 2), None = unmarked); ``allowed``:
        corrections are accepted now. The chosen cell is kept."""
        self._marks, self._allowed = tuple(marks), bool(allowed)
        sel = self.selected()
        self.table.setRowCount(len(marks))
        for row, k in enumerate(range(len(marks), 0, -1)):
            cells = [str(k), self._word(marks[k - 1][0]), self._word(marks[k - 1][1])]
            for col, t in enumerate(cells):
                item = self.table.item(row, col)
                if item is None:
                    item = QTableWidgetItem()
                    self.table.setItem(row, col, item)
                item.setText(t)
                item.setData(Qt.UserRole, (k, col))
                item.setFlags(Qt.ItemIsEnabled | (Qt.ItemIsSelectable if col > 0 else Qt.NoItemFlags))
        if sel is not None and sel[0] <= len(marks):
            self.select(*sel)
        self._selected_changed()

    def selected(self) -> Optional[Tuple[int, int]]:
        """(trial, movement) of the chosen cell, or None."""
        items = self.table.selectedItems()
        if not items:
            return None
        k, col = items[0].data(Qt.UserRole)
        return (int(k), int(col)) if col in (1, 2) else None

    def select(self, trial: int, movement: int) -> None:
        """Choose trial ``trial``'s movement ``movement``."""
        self.table.setCurrentCell(self.table.rowCount() - trial, movement)

    def _selected_changed(self) -> None:
        sel = self.selected()
        self.hit.setEnabled(sel is not None and self._allowed)
        self.miss.setEnabled(sel is not None and self._allowed)
        self.label.setText(self.tr("Durchgang {k}, Bewegung {m}").format(k=sel[0], m=sel[1]) if sel
                           else self.tr("Keine Zelle gewählt"))

    def _emit(self, hit: bool) -> None:
        sel = self.selected()
        if sel is not None:
            self.correct.emit(sel[0], sel[1], hit)
