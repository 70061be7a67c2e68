"""Polling helper shared by the tests: wait for a condition without a timing assertion."""
from __future__ import annotations

import time
from typing import Callable


def wait_for(pred: Callable[[], object], timeout: float = 3.0, period: float = 0.01) -> bool:
    """Poll ``pred`` every ``period`` s until it is truthy or ``timeout`` s passed; its last value."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(period)
    return bool(pred())
