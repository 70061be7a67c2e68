"""Idempotent teach calls: a retried call with the same client request id gets the same reply and
changes nothing a second time.

ROS-free. A GUI on another machine may lose the reply of a call it made (the link dropped after the
teach node acted, the node was killed after journaling) and retry it. Each state-changing call can
carry a ``request_id`` (any text up to :data:`MAX_ID_LENGTH` printable characters; '' = not
idempotent, the old behaviour). The session runs the call through :meth:`ReplyMemory.run`:

- a new id runs the command; every journal event the command writes on the calling thread carries
  the id (``request_id`` field, see :func:`tagged`), and the reply is remembered;
- the same id again (while the first is still running: after it finishes) returns the remembered
  reply without running the command;
- after a restart the memory is rebuilt from the journal (:meth:`ReplyMemory.from_events`): an id
  found there was accepted (a refusal journals nothing and changes nothing), so the retry is answered
  ``ok`` with a message saying it was accepted before; refusals are remembered only in memory (a refused
  call retried after a restart is simply evaluated again, which cannot count it twice).

The client side: :class:`RequestIds` makes the ids (a random per-client prefix plus a sequence
number) and :func:`call_with_retries` retries one call, with the same id, when its reply was lost.
"""
from __future__ import annotations

import threading
import time
import uuid
from collections import OrderedDict
from contextlib import contextmanager
from typing import Any, Callable, Dict, Iterable, Iterator, Optional, Tuple, Type

from .interface import Reply

MAX_ID_LENGTH = 64
"""Longest request id accepted [characters]."""

DEFAULT_CAPACITY = 4096
"""Request ids remembered (the oldest are forgotten first); a session has a few hundred calls."""

_local = threading.local()


def request_id_problem(rid: Any) -> str:
    """'' when ``rid`` is a usable request id ('' included: no id); else why not."""
    if not isinstance(rid, str):
        return f"request_id must be text, got {type(rid).__name__}"
    if len(rid) > MAX_ID_LENGTH:
        return f"request_id is {len(rid)} characters long; at most {MAX_ID_LENGTH} are accepted"
    if rid and not all(33 <= ord(ch) < 127 for ch in rid):
        return "request_id must be printable ASCII without spaces"
    return ""


def current_request_id() -> str:
    """The request id of the call running on this thread ('' outside one)."""
    return getattr(_local, "rid", "")


@contextmanager
def _running(rid: str) -> Iterator[None]:
    before = current_request_id()
    _local.rid = rid
    try:
        yield
    finally:
        _local.rid = before


def tagged(fields: Dict[str, Any]) -> Dict[str, Any]:
    """``fields`` plus ``request_id`` when a call with an id runs on this thread (journal events of
    that call); the same dict otherwise. Events of the session's worker thread are never tagged."""
    rid = current_request_id()
    if not rid or "request_id" in fields:
        return fields
    return dict(fields, request_id=rid)


def accepted_before(rid: str, types: Iterable[str]) -> Reply:
    """The reply to a retried id that the journal shows accepted before a restart."""
    return Reply.accept(f"accepted before (request {rid}, journaled as {', '.join(types)}); not applied again")


class ReplyMemory:
    """Replies of recent request ids (thread-safe). ``capacity``: ids kept, oldest forgotten first."""

    def __init__(self, capacity: int = DEFAULT_CAPACITY) -> None:
        if int(capacity) < 1:
            raise ValueError(f"capacity must be at least 1, got {capacity!r}")
        self.capacity = int(capacity)
        self._done: "OrderedDict[str, Reply]" = OrderedDict()
        self._running: Dict[str, threading.Event] = {}
        self._lock = threading.Lock()
        self.repeats = 0          # retried calls answered from memory (diagnostics, tests)

    @classmethod
    def from_events(cls, events: Iterable[dict], capacity: int = DEFAULT_CAPACITY) -> "ReplyMemory":
        """The memory after a restart: every id the journal's events carry, as accepted."""
        seen: "OrderedDict[str, list]" = OrderedDict()
        for e in events:
            rid = e.get("request_id")
            if isinstance(rid, str) and rid:
                seen.setdefault(rid, []).append(str(e.get("type", "?")))
        mem = cls(capacity)
        for rid, types in list(seen.items())[-mem.capacity:]:
            mem._done[rid] = accepted_before(rid, types)
        return mem

    def __len__(self) -> int:
        with self._lock:
            return len(self._done)

    def lookup(self, rid: str) -> Optional[Reply]:
        """The remembered reply of ``rid``, or None."""
        with self._lock:
            return self._done.get(rid)

    def run(self, rid: str, command: Callable[[], Reply], wait: float = 60.0) -> Reply:
        """``command()`` once per ``rid`` ('' = always run, untagged); its events are tagged with the
        id. A second call with a running id waits (up to ``wait`` s) for the first and returns its
        reply. A command that raises leaves nothing remembered (the exception propagates)."""
        if not rid:
            return command()
        why = request_id_problem(rid)
        if why:
            return Reply.refuse(why)
        while True:
            with self._lock:
                done = self._done.get(rid)
                if done is not None:
                    self._done.move_to_end(rid)
                    self.repeats += 1
                    return done
                busy = self._running.get(rid)
                if busy is None:
                    mine = self._running[rid] = threading.Event()
                    break
            if not busy.wait(wait):
                return Reply.refuse(f"request {rid} is still being handled; try again")
        reply: Optional[Reply] = None
        try:
            with _running(rid):
                reply = command()
            return reply
        finally:
            with self._lock:
                if reply is not None:
                    self._done[rid] = reply
                    while len(self._done) > self.capacity:
                        self._done.popitem(last=False)
                del self._running[rid]
            mine.set()


class RequestIds:
    """Request ids of one client: ``<prefix>-<n>`` with a random 12-hex-digit prefix per client
    (a new GUI process never reuses an old one's ids) and n counting from 1 (thread-safe)."""

    def __init__(self, prefix: Optional[str] = None) -> None:
        self.prefix = prefix if prefix is not None else uuid.uuid4().hex[:12]
        why = request_id_problem(self.prefix + "-0")
        if why:
            raise ValueError(why)
        self._n = 0
        self._lock = threading.Lock()

    def next(self) -> str:
        with self._lock:
            self._n += 1
            return f"{self.prefix}-{self._n}"


def call_with_retries(call: Callable[[], Any], transient: Tuple[Type[BaseException], ...], attempts: int = 4,
                      pause: float = 0.5, sleep: Callable[[float], None] = time.sleep,
                      on_retry: Callable[[int, BaseException], None] = lambda n, exc: None) -> Any:
    """``call()`` until it returns, at most ``attempts`` times; an exception of a ``transient``
    type (the reply was lost) waits ``pause`` s (doubling each time) and tries again; the last
    one propagates. The caller makes ``call`` send the same request id every time."""
    if attempts < 1:
        raise ValueError(f"attempts must be at least 1, got {attempts!r}")
    for n in range(1, attempts + 1):
        try:
            return call()
        except transient as exc:
            if n == attempts:
                raise
            on_retry(n, exc)
            sleep(pause * 2 ** (n - 1))
    raise AssertionError("unreachable")
