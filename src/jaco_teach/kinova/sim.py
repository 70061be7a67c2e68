"""Wiring for simulation: a fake arm on a python-can ``virtual`` channel, and the host's link to it.

Virtual buses connect only within one process, so the fake arm lives beside the driver (in the node
when ``fake_arm`` is set, in tests, in the benchmark). Both ends speak CAN FD frames, the same bytes a
lab bus would carry.
"""
from __future__ import annotations

import can

from . import protocol as p
from .fake_arm import FakeArm, make_fake_arm
from .link import CanLink, open_can_bus
from .settings import FakeArmConfig


class SimArm:
    """A running :class:`FakeArm` on virtual channel ``channel``; :meth:`host_link` gives the driver's end."""

    def __init__(self, channel: str, config: FakeArmConfig | None = None, driver_model=None) -> None:
        self.channel = channel
        self._buses: list[can.BusABC] = []
        arm_bus = self._bus()
        self.fake: FakeArm = make_fake_arm(CanLink(arm_bus, accept=p.JOINT_ADDRESSES), config or FakeArmConfig(),
                                           driver_model=driver_model)
        self.fake.start()

    def _bus(self) -> can.BusABC:
        bus = open_can_bus("virtual", self.channel)
        self._buses.append(bus)
        return bus

    def host_link(self) -> CanLink:
        """A new host-side link (listens to address 0x00) on the same channel."""
        return CanLink(self._bus(), accept=[p.HOST])

    def close(self) -> None:
        """Stop the fake arm and shut every bus it opened."""
        self.fake.stop()
        for bus in self._buses:
            bus.shutdown()
        self._buses.clear()
