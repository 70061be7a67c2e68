"""Making a window fit its screen: a text scale chosen for the screen, scrolling for what is left,
fullscreen (kiosk) on a chosen screen.

Both windows are built for a participant 1.5 m from a 24" screen (``config/gui.yaml``: 20 pt text,
64 px buttons). On a 1366x768 laptop or a 1024x600 panel that does not fit, so :func:`fit_scale`
finds the largest text scale at which the window, laid out at the given size, has no layout problem
(:func:`layout_problems`: overlapping, cut or squeezed controls, content that only scrolling shows);
whatever still does not fit at the smallest scale scrolls (the windows put their content in scroll
areas, so no control is ever squeezed below its size and drawn over another).
"""
from __future__ import annotations

from typing import Callable, List, Optional, Sequence, Tuple

from PyQt5.QtCore import QPoint, QRect, QSize
from PyQt5.QtWidgets import (QAbstractButton, QAbstractScrollArea, QApplication, QComboBox, QLabel, QLayout, QLineEdit,
                             QPlainTextEdit, QProgressBar, QScrollArea, QSlider, QTableWidget, QWidget)

SCALES: Sequence[float] = (1.0, 0.92, 0.85, 0.78, 0.72, 0.66, 0.6)
"""Text scales tried, largest first."""


CONTROLS = (QAbstractButton, QLabel, QSlider, QProgressBar, QPlainTextEdit, QLineEdit, QComboBox, QTableWidget)
"""What counts as a control for the geometry checks (a label only when it has text)."""
_COMPOSITE = (QComboBox, QTableWidget, QPlainTextEdit)


def rect_in(win: QWidget, w: QWidget) -> QRect:
    """``w``'s rectangle in ``win``'s coordinates, px."""
    return QRect(w.mapTo(win, QPoint(0, 0)), w.size())


def controls(win: QWidget) -> List[QWidget]:
    """The visible controls of ``win`` (the inner parts of combo boxes, tables and text fields left out)."""
    out = []
    for w in win.findChildren(QWidget):
        if not isinstance(w, CONTROLS) or not w.isVisibleTo(win):
            continue
        if isinstance(w, QLabel) and not w.text():
            continue
        p, inner = w.parentWidget(), False
        while p is not None and p is not win:
            inner = inner or isinstance(p, _COMPOSITE)
            p = p.parentWidget()
        if not inner:
            out.append(w)
    return out


def describe(w: QWidget) -> str:
    """Type, object name and the start of the text of ``w`` (for messages)."""
    text = w.text() if hasattr(w, "text") and callable(w.text) else ""
    return f"{type(w).__name__}#{w.objectName()}({str(text)[:30]!r})"


def layout_problems(win: QWidget, scroll_ok: bool = False, must_see: Sequence[QWidget] = ()) -> List[str]:
    """What is wrong with ``win``'s geometry as laid out now, one sentence each (empty: nothing).

    Two visible controls overlapping; a control outside the window, cut by a parent or smaller than
    its minimum size hint (text cut off); a control that needs horizontal scrolling; a control a
    scroll area shows only by scrolling, unless ``scroll_ok`` (still reported for ``must_see``); a
    scroll area that can scroll at all, unless ``scroll_ok``; one that scrolls sideways, always.
    """
    found: List[str] = []
    must = set(id(w) for w in must_see)
    whole = win.rect()
    seen: List[Tuple[QWidget, QRect]] = []          # the part of each control that is on screen
    for a in controls(win):
        ra = rect_in(win, a)
        clip, p, scrolled = QRect(whole), a.parentWidget(), False
        while p is not None and p is not win:
            area = p.parentWidget()
            pr = rect_in(win, p)
            if isinstance(area, QAbstractScrollArea) and p is area.viewport():
                if ra.left() < pr.left() or ra.right() > pr.right():
                    found.append(f"{describe(a)} needs horizontal scrolling")
                elif not pr.contains(ra):
                    scrolled = True
                    if not scroll_ok or id(a) in must:
                        found.append(f"{describe(a)} {ra.getRect()} is scrolled out of view {pr.getRect()}")
                clip = clip.intersected(pr)
                p = area.parentWidget()          # the area itself holds the viewport only
                continue
            if not scrolled and not pr.contains(ra):
                found.append(f"{describe(a)} {ra.getRect()} is cut by {describe(p)} {pr.getRect()}")
                break
            p = area
        if not scrolled and not whole.contains(ra):
            found.append(f"{describe(a)} {ra.getRect()} is outside the window {whole.getRect()}")
        if isinstance(a, (QAbstractButton, QSlider, QComboBox, QLineEdit)):
            need = a.minimumSizeHint()
            if a.width() < need.width() or a.height() < need.height():
                found.append(f"{describe(a)} is {a.width()}x{a.height()}, needs {need.width()}x{need.height()}")
        vis = ra.intersected(clip)
        if not vis.isEmpty():
            for b, rb in seen:
                if vis.intersects(rb):
                    found.append(f"{describe(a)} {vis.getRect()} overlaps {describe(b)} {rb.getRect()}")
            seen.append((a, vis))
    for area in win.findChildren(QScrollArea):
        if not area.isVisibleTo(win):
            continue
        if area.horizontalScrollBar().maximum() > 0:
            found.append(f"{describe(area)} scrolls sideways")
        if not scroll_ok and area.verticalScrollBar().maximum() > 0:
            found.append(f"{describe(area)} needs scrolling ({area.verticalScrollBar().maximum()} px)")
    return found


def _geometry(widget: QWidget) -> tuple:
    """Where ``widget`` and every widget in it are, px, and which are visible."""
    return tuple((w.geometry().getRect(), w.isVisible()) for w in [widget] + widget.findChildren(QWidget))


def settle(widget: QWidget, passes: int = 20) -> None:
    """Let ``widget``'s layouts take their geometry now (style, sizes, scroll areas): layout passes
    until nothing moves, at most ``passes``.

    One pass is not enough: a new text in a word-wrapped label is laid out height-for-width, and a
    scroll area's body follows one pass later (the experimenter panel's marks box came out 53 px
    taller after one pass than at rest, which put its buttons out of view).
    """
    widget.ensurePolished()
    before = None
    for _ in range(passes):
        for lay in [widget.layout()] + [w.layout() for w in widget.findChildren(QWidget)]:
            if lay is not None:
                lay.activate()
        QApplication.sendPostedEvents()
        QApplication.processEvents()
        now = _geometry(widget)
        if now == before:
            return
        before = now


def fit_scale(apply: Callable[[float], None], widget: QWidget, size: QSize,
              ok: Optional[Callable[[], bool]] = None, scales: Sequence[float] = SCALES) -> float:
    """Apply the largest of ``scales`` (via ``apply(scale)``) at which ``widget`` resized to ``size``
    has no layout problems (``ok()``, default: :func:`layout_problems` finds none); the smallest when
    none does. Returns the scale applied; ``widget`` is left at ``size``."""
    ok = ok or (lambda: not layout_problems(widget))
    # While scales are tried the window must not grow to a scale's minimum size (that would also take
    # a full-screen window out of full screen); afterwards the minimum is the chosen scale's.
    lay = widget.layout()
    if lay is not None:
        lay.setSizeConstraint(QLayout.SetNoConstraint)
    widget.setMinimumSize(0, 0)
    if widget.size() != size:
        widget.resize(size)
    chosen = scales[-1]
    for s in scales:
        apply(s)
        settle(widget)
        if ok():
            chosen = s
            break
    widget.setMinimumSize(widget.minimumSizeHint().boundedTo(size))
    return chosen


def place(widget: QWidget, screen: Optional[int] = None, fullscreen: bool = False,
          fit: Optional[Callable[[QSize], float]] = None, size: Optional[QSize] = None) -> None:
    """Show ``widget`` on screen number ``screen`` (None: the primary), fullscreen or at ``size``
    (clipped to the screen's free area); ``fit(size)`` scales its content for that size first.

    Raises ValueError naming the screens there are when ``screen`` does not exist.
    """
    screens = QApplication.screens()
    if screen is None:
        target = QApplication.primaryScreen()
    elif 0 <= screen < len(screens):
        target = screens[screen]
    else:
        names = ", ".join(f"{i}: {s.name()} {s.geometry().width()}x{s.geometry().height()}"
                          for i, s in enumerate(screens))
        raise ValueError(f"there is no screen {screen}; screens: {names or 'none'}")
    area = target.geometry() if fullscreen else target.availableGeometry()
    want = QSize(area.width(), area.height()) if fullscreen or size is None else size.boundedTo(area.size())
    if not fullscreen:
        want = want.boundedTo(QSize(area.width(), max(200, area.height() - 40)))   # the title bar
    if widget.windowHandle() is None:
        widget.create()
    if widget.windowHandle() is not None:
        widget.windowHandle().setScreen(target)
    widget.move(area.topLeft())
    widget.resize(want)
    widget.show()
    if fit is not None:
        settle(widget)
        fit(want)
    if fullscreen:
        widget.showFullScreen()      # last: scaling a full-screen window could take it out of full screen
