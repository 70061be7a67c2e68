"""Look of the participant window and experimenter panel: large text and targets, clear states.

Readable at lab distance: the participant sits back from the screen while watching the arm, so text
is 20 pt and more, every button is at least ``button_min_height`` pixels tall, and state is shown
by colour *and* text (a playing panel is framed and says so; a heart is filled and says so).
"""
from __future__ import annotations

from .settings import GuiSettings

HEART_EMPTY = "\u2661"   # white heart suit
HEART_FULL = "\u2665"    # black heart suit (drawn red)
PLAY = "\u25B6"          # black right-pointing triangle


def stylesheet(s: GuiSettings, scale: float = 1.0) -> str:
    """Qt style sheet for both windows, from the sizes in ``config/gui.yaml`` times ``scale`` (a
    smaller screen; see ``gui.fit``)."""
    h = max(24, int(round(s.button_min_height * scale)))
    ind = max(16, h // 2)
    font = max(8, int(round(s.font_pt * scale)))
    head = max(9, int(round(s.heading_pt * scale)))
    return f"""
QWidget {{ font-size: {font}pt; }}
QPushButton {{ min-height: {h}px; padding: 4px 18px; border: 2px solid #555; border-radius: 8px;
               background: #f4f4f4; }}
QPushButton:focus {{ border: 4px solid #1565c0; }}
QPushButton:disabled {{ color: #9a9a9a; border-color: #c8c8c8; background: #ececec; }}
QPushButton#heart {{ font-size: {head}pt; min-height: {int(h * 1.4)}px; }}
QPushButton#heart:checked {{ background: #ffe3e3; border-color: #c62828; color: #c62828; }}
QPushButton#submit {{ background: #2e7d32; color: white; font-weight: bold; }}
QPushButton#submit:disabled {{ background: #a5c8a7; color: #eeeeee; }}
QPushButton#demonstration:checked {{ background: #fff3cd; border-color: #b26a00; }}
QPushButton#estop {{ background: #c62828; color: white; font-weight: bold;
                     min-height: {int(h * 1.5)}px; border: 4px solid #7f0000; }}
QPushButton#hit {{ background: #e8f5e9; }}
QPushButton#miss {{ background: #fdecea; }}
QCheckBox {{ min-height: {int(h * 0.75)}px; spacing: 14px; }}
QCheckBox::indicator {{ width: {ind}px; height: {ind}px; }}
QCheckBox:focus {{ color: #1565c0; text-decoration: underline; }}
QLabel#heading {{ font-size: {head}pt; font-weight: bold; }}
QLabel#trial {{ font-size: {head}pt; font-weight: bold; }}
QLabel#status {{ color: #111; font-weight: bold; }}
QLabel#hint {{ color: #444; font-size: {max(8, int(font * 0.8))}pt; }}
QLabel#instructions {{ color: #111; }}
QLabel#endtitle {{ font-size: {int(head * 1.3)}pt; font-weight: bold; color: #2e7d32; }}
QLabel#info {{ background: #e3f2fd; color: #0d3c61; border: 3px solid #1565c0; border-radius: 6px;
               padding: 4px 8px; }}
QLabel#speedeffective {{ color: #5d4000; }}
QLabel#error {{ background: #fdecea; color: #8e0000; border: 3px solid #c62828; border-radius: 6px;
                padding: 4px 8px; font-weight: bold; }}
QLabel#notice {{ background: #fff3cd; color: #5d4000; border: 3px solid #b26a00; border-radius: 6px;
                 padding: 4px 8px; }}
QLabel#playing {{ color: #1565c0; font-weight: bold; }}
QFrame#movement {{ border: 3px solid #9e9e9e; border-radius: 12px; background: #fafafa; }}
QFrame#movement[playing="true"] {{ border: 6px solid #1565c0; background: #e3f2fd; }}
QFrame#central {{ border: none; }}
QSlider {{ min-height: {h}px; }}
QSlider::groove:horizontal {{ height: 12px; background: #cfcfcf; border-radius: 6px; }}
QSlider::handle:horizontal {{ width: {ind + 8}px; margin: -{ind // 2}px 0; background: #1565c0;
                              border-radius: {(ind + 8) // 2}px; }}
QSlider::handle:horizontal:disabled {{ background: #b0b0b0; }}
QSlider:focus {{ border: 3px solid #1565c0; border-radius: 6px; }}
QLineEdit, QComboBox {{ min-height: {int(h * 0.75)}px; }}
QProgressBar {{ min-height: {h // 2}px; text-align: center; color: #111; background: white;
                border: 2px solid #777; border-radius: 6px; }}
QProgressBar::chunk {{ background: #90caf9; border-radius: 4px; }}
"""
