"""First contact with an arm on any :class:`~jaco_teach.kinova.link.Link`: read every joint once, move nothing."""
from __future__ import annotations

import time
from typing import Sequence

from ..link import Link
from ..protocol import Command, decode_state, position_request


def probe(link: Link, timeout: float = 0.5, addresses: Sequence[int] = (0x10, 0x11, 0x12, 0x13, 0x14, 0x15)) -> dict:
    """Ask each actuator for its position once (0x01, which moves nothing) and collect the 0x02 replies
    within ``timeout`` s: ``{address: ActuatorState}`` (position deg, speed deg/s, torque N m)."""
    for a in addresses:
        link.send(position_request(a))
    got: dict = {}
    deadline = time.monotonic() + timeout
    while len(got) < len(addresses) and time.monotonic() < deadline:
        m = link.recv(max(0.0, deadline - time.monotonic()))
        if m is not None and m.command == Command.SEND_ACTUALPOSITION and m.source in addresses:
            got[m.source] = decode_state(m)
    return got
