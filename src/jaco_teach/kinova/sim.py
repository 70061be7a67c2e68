"""The simulation rig: a fake arm on an in-process CAN bus, its clock, and the host's link to it.

The bus connects only within one process, so the fake arm lives beside the driver (in the driver node
with ``link: fake``, in the teach node with ``arm: sim``, in tests and the benchmark). Both ends speak
CAN FD frames, the same bytes a lab bus would carry. In lockstep the bus is :class:`SimBus`, a python-can
``BusABC`` that hands frames over without copying them; the threaded rig uses python-can's ``virtual``
interface.

By default the rig runs in *lockstep* on a :class:`~jaco_teach.clock.SimClock`: the fake arm has no
thread; the plant integrates exactly the simulated time the clock moves, and the host's link
(:class:`LockstepLink`) has the actuators answer what the driver sent before it reads. Waiting for a
reply that has not come (a silent arm, latency) costs simulated time, not wall time. Give the driver
``rig.clock`` and it steps the whole simulation from its control loop: as fast as the CPU allows, and
with the same result at any host load. ``lockstep=False`` runs the fake arm in its own thread on the
wall clock (the benchmark's stand-in for a real arm).
"""
from __future__ import annotations

import threading
from collections import deque

import can
import numpy as np

from ..clock import SimClock
from . import protocol as p
from .fake_arm import FakeArm, make_fake_arm
from .link import CanLink, Link, open_can_bus
from .protocol import Message
from .settings import FakeArmConfig


class SimBus(can.BusABC):
    """An in-process CAN bus of the lockstep rig: every frame one end sends reaches each other end on the
    same ``channel`` (a :class:`SimChannel`), in order, timestamp kept.

    Unlike python-can's ``virtual`` interface it does not copy frames (a third of the lockstep rig's send
    path went to ``deepcopy``): :class:`~jaco_teach.kinova.link.CanLink` builds a new frame for every
    send and never touches it again, and receivers only read frames. ``recv`` never blocks: in lockstep
    a frame that is not there yet can only come from a later step of the simulation.
    """

    def __init__(self, channel: "SimChannel", **kwargs) -> None:
        super().__init__(channel=channel, **kwargs)
        self.channel_info = f"lockstep channel {channel.name}"
        self._hub = channel
        self._queue: deque = deque()
        self._open = True
        channel.join(self)

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        if not self._open:
            raise can.CanOperationError("the bus is shut down")
        for bus in self._hub.peers(self):
            bus._queue.append(msg)  # deque.append is atomic: no lock for the one writer per end

    def _recv_internal(self, timeout: float | None):
        if not self._open:
            raise can.CanOperationError("the bus is shut down")
        try:
            return self._queue.popleft(), False
        except IndexError:
            return None, False

    def pending(self) -> int:
        """Frames waiting on this end, not yet received."""
        return len(self._queue)

    def shutdown(self) -> None:
        if self._open:
            self._open = False
            self._hub.leave(self)
        super().shutdown()


class SimChannel:
    """The wire between the :class:`SimBus` ends of one rig (``name`` for messages)."""

    def __init__(self, name: str) -> None:
        self.name = name
        self._lock = threading.Lock()
        self._buses: tuple = ()

    def join(self, bus: SimBus) -> None:
        with self._lock:
            self._buses = self._buses + (bus,)

    def leave(self, bus: SimBus) -> None:
        with self._lock:
            self._buses = tuple(b for b in self._buses if b is not bus)

    def peers(self, bus: SimBus) -> tuple:
        """Every end but ``bus`` (a snapshot: a join or leave meanwhile does not disturb a send)."""
        return tuple(b for b in self._buses if b is not bus)


class LockstepLink(Link):
    """The host's end of a lockstep rig: a :class:`CanLink` whose reads first let the fake arm answer.

    ``recv(timeout)`` pumps the fake arm, returns the first frame for the host, and otherwise advances the
    rig's clock to the next delayed reply or to the timeout, whichever comes first.
    """

    def __init__(self, inner: CanLink, fake: FakeArm, clock: SimClock) -> None:
        self.inner = inner
        self.fake = fake
        self.clock = clock

    @property
    def stats(self):
        return self.inner.stats

    def send(self, msg: Message) -> None:
        self.inner.send(msg)

    def recv(self, timeout: float) -> Message | None:
        clock = self.clock
        deadline = clock.now() + max(0.0, timeout)
        while True:
            self.fake.pump()
            msg = self.inner.recv(0.0)
            if msg is not None:
                self.last_age = self.inner.last_age
                return msg
            t_next = min(deadline, self.fake.next_event())
            if t_next <= clock.now():
                return None
            clock.advance_to(t_next)

    def close(self) -> None:
        self.inner.close()


class SimArm:
    """A fake arm on virtual channel ``channel``; :meth:`host_link` gives the driver's end.

    ``clock``: the SimClock to run on (a new one starting at 0 s by default; ``rig.clock``), ignored when
    ``lockstep`` is False (then the fake arm runs its own thread on the wall clock and ``clock`` is None).
    """

    def __init__(self, channel: str, config: FakeArmConfig | None = None, driver_model=None, *,
                 clock: SimClock | None = None, lockstep: bool = True) -> None:
        self.channel = channel
        self.lockstep = lockstep
        self.clock: SimClock | None = (clock if clock is not None else SimClock()) if lockstep else None
        self._buses: list[can.BusABC] = []
        self._wire = SimChannel(channel)
        self._links: list[Link] = []
        arm_link = CanLink(self._bus(), accept=p.JOINT_ADDRESSES, clock=self.clock)
        self.fake: FakeArm = make_fake_arm(arm_link, config or FakeArmConfig(), driver_model=driver_model)
        if lockstep:
            self.fake.attach(self.clock)
        else:
            self.fake.start()

    def _bus(self) -> can.BusABC:
        if self.lockstep:
            # frames are stamped with simulated time, which SimBus keeps
            bus: can.BusABC = SimBus(self._wire)
        else:
            bus = open_can_bus("virtual", self.channel)
        self._buses.append(bus)
        return bus

    def host_link(self) -> Link:
        """A new host-side link (listens to address 0x00) on the same channel."""
        inner = CanLink(self._bus(), accept=[p.HOST], clock=self.clock)
        link: Link = LockstepLink(inner, self.fake, self.clock) if self.lockstep else inner
        self._links.append(link)
        return link

    def true_positions(self, times) -> "np.ndarray":
        """The fake arm's true joints (M, 6) rad at clock times ``times`` (M,) s (see
        :meth:`FakeArm.true_positions`)."""
        return self.fake.true_positions(times)

    def close(self) -> None:
        """Stop the fake arm and shut every bus it opened."""
        self.fake.stop()
        for link in self._links:
            link.close()
        self._links.clear()
        for bus in self._buses:
            try:
                bus.shutdown()
            except can.CanError:
                pass
        self._buses.clear()
