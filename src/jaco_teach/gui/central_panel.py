"""Group 2's central sliders: exploration (five levels) and execution speed.

A slider sends its value when the participant lets go of it (mouse), or once the arrow keys have
rested for ``slider_settle_ms`` (so holding a key sends one value, not fifteen journaled ones), never
while it is being dragged; it shows what the teach node reports back, and goes back to the node's
value when a request is refused.
"""
from __future__ import annotations

from PyQt5.QtCore import QEvent, QLocale, Qt, QTimer, pyqtSignal
from PyQt5.QtWidgets import QFrame, QLabel, QSlider, QVBoxLayout, QWidget

from jaco_teach.config.defaults import SPEED_RANGE
from jaco_teach.study.interface import EXPLORATION_LEVELS

from .settings import GuiSettings


class CentralPanel(QFrame):
    """Exploration and speed sliders. Signals ``exploration_chosen(level)``, ``speed_chosen(factor)``."""

    exploration_chosen = pyqtSignal(int)
    speed_chosen = pyqtSignal(float)

    def __init__(self, settings: GuiSettings, parent: QWidget | None = None):
        super().__init__(parent)
        self.setObjectName("central")
        self._settings = settings
        self._speed_range: tuple[float, float] | None = None
        lay = QVBoxLayout(self)
        lay.setSpacing(10)
        self.exploration_title = QLabel(self)
        self.exploration_title.setObjectName("heading")
        self.exploration_title.setAlignment(Qt.AlignCenter)
        self.exploration = QSlider(Qt.Horizontal, self)
        self.exploration.setObjectName("exploration")
        self.exploration.setRange(0, EXPLORATION_LEVELS - 1)
        self.exploration.setPageStep(1)
        self.exploration.setTickPosition(QSlider.TicksBelow)
        self.exploration.setTickInterval(1)
        self.exploration.setValue((EXPLORATION_LEVELS - 1) // 2)
        self.exploration_value = QLabel(self)
        self.exploration_value.setAlignment(Qt.AlignCenter)
        self.speed_title = QLabel(self)
        self.speed_title.setObjectName("heading")
        self.speed_title.setAlignment(Qt.AlignCenter)
        self.speed = QSlider(Qt.Horizontal, self)
        self.speed.setObjectName("speed")
        self.speed.setPageStep(1)
        self.speed.setTickPosition(QSlider.TicksBelow)
        self.speed_value = QLabel(self)
        self.speed_value.setAlignment(Qt.AlignCenter)
        # what the arm actually runs at, when the joints' limits slow it below the slider's value
        self.speed_effective = QLabel(self)
        self.speed_effective.setObjectName("speedeffective")
        self.speed_effective.setAlignment(Qt.AlignCenter)
        self._effective = 0.0
        for w in (self.exploration_title, self.exploration, self.exploration_value):
            lay.addWidget(w)
        lay.addSpacing(24)
        for w in (self.speed_title, self.speed, self.speed_value, self.speed_effective):
            lay.addWidget(w)
        lay.addStretch(1)
        self.set_speed_range(*SPEED_RANGE)   # until the node reports its range
        self.set_speed(1.0)

        self._settle = {}
        for name, slider in (("exploration", self.exploration), ("speed", self.speed)):
            t = QTimer(self)
            t.setSingleShot(True)
            t.setInterval(settings.slider_settle_ms)
            t.timeout.connect(lambda n=name: self._send(n))
            self._settle[name] = t
            slider.sliderReleased.connect(lambda n=name: self._send(n))
        self.exploration.valueChanged.connect(self._exploration_moved)
        self.speed.valueChanged.connect(self._speed_moved)
        self.retranslate()

    # -- speed scale ----------------------------------------------------------------------------
    def set_speed_range(self, lo: float, hi: float) -> None:
        """Slider bounds from the node's accepted speed range (factors, dimensionless)."""
        if (lo, hi) == self._speed_range:
            return
        current = self.speed_factor() if self._speed_range is not None else 1.0
        self._speed_range = (lo, hi)
        steps = max(1, int(round((hi - lo) / self._settings.speed_step)))
        self.speed.blockSignals(True)
        self.speed.setRange(0, steps)
        self.speed.setTickInterval(max(1, steps // 10))
        self.speed.blockSignals(False)
        self.set_speed(current)

    def speed_factor(self) -> float:
        """Speed factor at the slider's position."""
        lo, hi = self._speed_range or SPEED_RANGE
        return round(lo + self.speed.value() * (hi - lo) / max(1, self.speed.maximum()), 6)

    def set_speed(self, factor: float) -> None:
        """Show ``factor`` without sending it (state from the node)."""
        lo, hi = self._speed_range or SPEED_RANGE
        pos = int(round((factor - lo) / (hi - lo) * self.speed.maximum()))
        self.speed.blockSignals(True)
        self.speed.setValue(max(0, min(self.speed.maximum(), pos)))
        self.speed.blockSignals(False)
        self._show_speed(factor)

    def set_effective(self, factor: float) -> None:
        """Show the factor the current pair runs at (0: none known); said only when it is lower than
        the slider's."""
        self._effective = float(factor)
        self._show_effective()

    def _show_effective(self) -> None:
        f = self._effective
        if f > 0 and f < self.speed_factor() - 0.005:
            self.speed_effective.setText(self.tr("tatsächlich etwa {factor} ×").format(
                factor=QLocale().toString(f, "f", 2)))
        else:
            self.speed_effective.setText("")

    def set_exploration(self, level: int) -> None:
        """Show exploration ``level`` (0..4) without sending it."""
        self.exploration.blockSignals(True)
        self.exploration.setValue(level)
        self.exploration.blockSignals(False)
        self._show_exploration()

    @property
    def dragging(self) -> bool:
        """True while the participant holds a slider or its value waits to be sent (do not overwrite it)."""
        return (self.speed.isSliderDown() or self.exploration.isSliderDown()
                or any(t.isActive() for t in self._settle.values()))

    def flush(self) -> None:
        """Send a value still settling now (e.g. before feedback is submitted)."""
        for name, t in self._settle.items():
            if t.isActive():
                self._send(name)

    # -- internals ----------------------------------------------------------------------------
    def _send(self, name: str) -> None:
        self._settle[name].stop()
        if name == "exploration":
            self.exploration_chosen.emit(self.exploration.value())
        else:
            self.speed_chosen.emit(self.speed_factor())

    def _exploration_moved(self, _value: int) -> None:
        self._show_exploration()
        if not self.exploration.isSliderDown():   # keyboard or click on the groove
            self._settle["exploration"].start()

    def _speed_moved(self, _value: int) -> None:
        self._show_speed(self.speed_factor())
        if not self.speed.isSliderDown():
            self._settle["speed"].start()

    def _level_names(self) -> list[str]:
        return [self.tr("sehr wenig"), self.tr("wenig"), self.tr("mittel"), self.tr("viel"),
                self.tr("sehr viel")]

    def _show_exploration(self) -> None:
        v = self.exploration.value()
        names = self._level_names()
        name = names[v] if len(names) == EXPLORATION_LEVELS else str(v + 1)
        self.exploration_value.setText(self.tr("{name} (Stufe {k} von {n})").format(
            name=name, k=v + 1, n=EXPLORATION_LEVELS))

    def _show_speed(self, factor: float) -> None:
        self.speed_value.setText(self.tr("{factor} × Normaltempo").format(
            factor=QLocale().toString(float(factor), "f", 2)))
        if hasattr(self, "speed_effective"):
            self._show_effective()

    def retranslate(self) -> None:
        """Set every text in the current language."""
        self.exploration_title.setText(self.tr("Erkundung"))
        self.exploration.setToolTip(self.tr("Wie stark die nächsten Bewegungen variieren (Pfeiltasten)"))
        self.exploration.setAccessibleName(self.tr("Erkundung"))
        self.speed_title.setText(self.tr("Geschwindigkeit"))
        self.speed.setToolTip(self.tr("Wie schnell der Arm die Bewegungen ausführt (Pfeiltasten)"))
        self.speed.setAccessibleName(self.tr("Geschwindigkeit"))
        self._show_exploration()
        self._show_speed(self.speed_factor())

    def changeEvent(self, event: QEvent) -> None:  # noqa: N802
        if event.type() == QEvent.LanguageChange:
            self.retranslate()
        super().changeEvent(event)
