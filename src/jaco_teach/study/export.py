"""Export a session journal to a ROS1 bag (rosbags library) and to a per-trial CSV.

The bag holds every journal event on ``/teach/journal`` (jaco_teach/JournalEvent, the line verbatim)
and typed views of the main events: ``/teach/feedback`` (FeedbackEvent), ``/teach/execution``
(ExecutionEvent) and ``/teach/hit_mark`` (MovementOutcome). Message types are registered from the
package's own msg/ text, so their md5 sums equal catkin's and ``rosbag info`` / rospy's rosbag read the
file. Bags are uncompressed by default (BZ2 on request; never LZ4, which Debian's rosbag cannot read).

Command line: ``python -m jaco_teach.study.export JOURNAL [--bag OUT.bag] [--csv OUT.csv]``.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional

from jaco_teach.config import package_path

from .journal import FILE_MODE, make_private_dir, open_private, read_events

MSG_TYPES = ("MovementOutcome", "JournalEvent", "FeedbackEvent", "ExecutionEvent")
"""Our message types that bags use, in dependency order."""

TOPICS = {
    "/teach/journal": "JournalEvent",
    "/teach/feedback": "FeedbackEvent",
    "/teach/execution": "ExecutionEvent",
    "/teach/hit_mark": "MovementOutcome",
}

CSV_COLUMNS = (
    "participant", "group", "trial", "pair_id", "preference", "guidance_1", "guidance_2",
    "correction_1", "correction_2", "save_fallback_1", "save_fallback_2", "replays_1", "replays_2",
    "exploration", "speed", "demonstrations", "fallback_loads", "hit_1", "hit_2", "hit_source_1",
    "hit_source_2", "distance_1", "distance_2", "t_shown", "t_feedback", "decision_time",
)
"""Per-trial CSV columns. exploration/speed: level and speed factor (slider value) the evaluated pair
was drawn and shown with. Times: unix seconds; decision_time: s from the end of the pair's last
execution to the feedback; distance_*: closest ball-hole distance, m (empty when unknown)."""


class ExportError(RuntimeError):
    """The bag or CSV cannot be written (target exists, msg files missing, journal empty)."""


def _typestore():
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    store = get_typestore(Stores.ROS1_NOETIC)
    types: Dict[str, Any] = {}
    for name in MSG_TYPES:
        path = package_path("msg", f"{name}.msg")
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise ExportError(f"cannot read message definition {path}: {exc.strerror}") from exc
        types.update(get_types_from_msg(text, f"jaco_teach/msg/{name}"))
    store.register(types)
    return store


def _stamp(store, t: float):
    sec = int(math.floor(t))
    nsec = int(round((t - sec) * 1e9))
    if nsec >= 1_000_000_000:
        sec, nsec = sec + 1, nsec - 1_000_000_000
    return store.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nsec)


def _header(store, seq: int, t: float):
    return store.types["std_msgs/msg/Header"](seq=seq, stamp=_stamp(store, t), frame_id="")


def _f(x: Any) -> float:
    return float("nan") if x is None else float(x)


def _outcome(store, trial: int, movement: int, replay: bool, out: Optional[dict], source: str):
    Outcome = store.types["jaco_teach/msg/MovementOutcome"]
    if not out:
        return Outcome(trial=trial, movement=movement, replay=replay, known=False, hit=False,
                       distance=math.nan, rest_x=math.nan, rest_y=math.nan, source="",
                       contact_known=False, contact=False)
    rest = out.get("rest") or [None, None]
    return Outcome(trial=trial, movement=movement, replay=replay, known=True, hit=bool(out.get("hit")),
                   distance=_f(out.get("distance")), rest_x=_f(rest[0]), rest_y=_f(rest[1]), source=source,
                   contact_known=out.get("contact") is not None, contact=bool(out.get("contact")))


def export_bag(journal: os.PathLike | str, bag: os.PathLike | str, *, compression: str = "none",
               overwrite: bool = False) -> Dict[str, int]:
    """Write the journal's events to ``bag``; return message counts per topic.

    ``compression``: 'none' or 'bz2'. An existing ``bag`` is refused unless ``overwrite``.
    """
    from rosbags.rosbag1 import Writer
    events = read_events(journal)
    if not events:
        raise ExportError(f"{journal}: the journal is empty")
    bag = Path(bag)
    if bag.exists():
        if not overwrite:
            raise ExportError(f"{bag} exists; refusing to overwrite it (pass overwrite=True / --force)")
        bag.unlink()
    if compression not in ("none", "bz2"):
        raise ExportError(f"compression must be 'none' or 'bz2' (LZ4 bags are unreadable by Debian's rosbag), "
                          f"got {compression!r}")
    store = _typestore()
    T = store.types
    counts = {topic: 0 for topic in TOPICS}
    make_private_dir(bag.parent)
    writer = Writer(bag)
    if compression == "bz2":
        writer.set_compression(Writer.CompressionFormat.BZ2)
    with writer:
        os.chmod(bag, FILE_MODE)          # participant data; the writer has created it, still empty
        conns = {topic: writer.add_connection(topic, f"jaco_teach/msg/{name}", typestore=store)
                 for topic, name in TOPICS.items()}

        def put(topic: str, msg: Any, t: float) -> None:
            name = f"jaco_teach/msg/{TOPICS[topic]}"
            writer.write(conns[topic], int(round(t * 1e9)), store.serialize_ros1(msg, name))
            counts[topic] += 1

        for e in events:
            t = float(e["t"])
            line = json.dumps(e, separators=(",", ":"))
            put("/teach/journal", T["jaco_teach/msg/JournalEvent"](
                header=_header(store, e["seq"], t), trial=e["trial"], type=e["type"], json=line), t)
            if e["type"] == "feedback":
                put("/teach/feedback", T["jaco_teach/msg/FeedbackEvent"](
                    header=_header(store, e["seq"], t), trial=e["trial"], pair_id=e["pair_id"],
                    preference=e["preference"], guidance=_bools(e["guidance"]),
                    correction=_bools(e["correction"]), save_fallback=_bools(e["save_fallback"])), t)
            elif e["type"] == "execution":
                ts = float(e["t_start"])
                put("/teach/execution", T["jaco_teach/msg/ExecutionEvent"](
                    header=_header(store, e["seq"], ts), trial=e["trial"], movement=e["movement"],
                    replay=bool(e["replay"]), t_start=ts, t_end=float(e["t_end"]), speed=float(e["speed"]),
                    outcome=_outcome(store, e["trial"], e["movement"], bool(e["replay"]), e.get("outcome"),
                                     "sim")), t)
            elif e["type"] == "hit_mark":
                put("/teach/hit_mark", _outcome(store, e["trial"], e["movement"], False,
                                                {"hit": e["hit"], "distance": e.get("distance")},
                                                e["source"]), t)
            elif e["type"] == "hit_correction":
                # the corrected mark on the same topic, naming the trial it is about
                put("/teach/hit_mark", _outcome(store, e["of_trial"], e["movement"], False, {"hit": e["hit"]},
                                                "correction"), t)
    return counts


def _bools(v: Iterable[Any]):
    import numpy as np
    return np.array([bool(x) for x in v], dtype=bool)


def trial_rows(events: List[dict]) -> List[dict]:
    """One dict per trial that got feedback (CSV_COLUMNS keys), from a journal's events."""
    start = events[0] if events and events[0]["type"] == "session_started" else {}
    rows: Dict[int, dict] = {}
    exploration, speed = None, None
    last_exec_end: Dict[int, float] = {}
    for e in events:
        k = e["trial"]
        if e["type"] == "learner_state" and exploration is None and speed is None:
            # the settings before any control; later ones come from the control events (a snapshot
            # may be journaled after a control it does not include: its after_seq says where it stands)
            exploration = e.get("exploration", exploration)
            speed = e.get("speed", speed)
        if k < 1:
            continue
        row = rows.setdefault(k, {c: "" for c in CSV_COLUMNS})
        row.update(participant=start.get("participant", ""), group=start.get("group", ""), trial=k)
        for key in ("replays_1", "replays_2", "demonstrations", "fallback_loads"):
            row[key] = row[key] or 0
        if e["type"] == "pair_proposed":
            row["pair_id"] = e["pair_id"]
            for key in ("hit_1", "hit_2", "hit_source_1", "hit_source_2", "distance_1", "distance_2"):
                row[key] = ""            # marks of a pair this one replaced within the trial do not count
            # the settings the evaluated pair was drawn and shown with (a later change acts on the next)
            row["exploration"] = exploration if exploration is not None else ""
            row["speed"] = speed if speed is not None else ""
            if row["t_shown"] == "":
                row["t_shown"] = e["t"]
        elif e["type"] == "execution":
            last_exec_end[k] = e["t_end"]
            if e["replay"]:
                row[f"replays_{e['movement']}"] += 1
        elif e["type"] == "control":
            if e["name"] == "exploration" and not e.get("clicked"):
                exploration = e["value"]
            elif e["name"] == "speed" and not e.get("clicked"):
                speed = e["value"]
            elif e["name"] == "load_fallback":
                row["fallback_loads"] += 1
        elif e["type"] == "demonstration" and e.get("used", True):
            row["demonstrations"] += 1
        elif e["type"] == "demonstration" and e.get("used", True):
            row["demonstrations"] += 1
        elif e["type"] == "hit_mark":
            m = e["movement"]
            row[f"hit_{m}"] = int(bool(e["hit"]))
            row[f"hit_source_{m}"] = e["source"]
            if e.get("distance") is not None:
                row[f"distance_{m}"] = e["distance"]
        elif e["type"] == "hit_correction" and e.get("of_trial") in rows:
            # an earlier trial's mark corrected by the experimenter (the original stays in the journal)
            m = e["movement"]
            rows[e["of_trial"]][f"hit_{m}"] = int(bool(e["hit"]))
            rows[e["of_trial"]][f"hit_source_{m}"] = "correction"
        elif e["type"] == "feedback":
            row.update(pair_id=e["pair_id"], preference=e["preference"], t_feedback=e["t"])
            for name in ("guidance", "correction", "save_fallback"):
                row[f"{name}_1"], row[f"{name}_2"] = (int(bool(x)) for x in e[name])
            if k in last_exec_end:
                row["decision_time"] = round(e["t"] - last_exec_end[k], 6)
    return [rows[k] for k in sorted(rows) if rows[k]["preference"] != ""]


def export_csv(journal: os.PathLike | str, csv_path: os.PathLike | str) -> int:
    """Write the per-trial CSV (CSV_COLUMNS); return the number of rows."""
    rows = trial_rows(read_events(journal))
    p = Path(csv_path)
    make_private_dir(p.parent)
    tmp = p.with_suffix(p.suffix + ".tmp")
    fd = open_private(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    with os.fdopen(fd, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_COLUMNS)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, p)
    return len(rows)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description="Export a jaco_teach session journal to a ROS1 bag and a CSV.")
    ap.add_argument("journal", help="the participant's .jsonl journal")
    ap.add_argument("--bag", help="bag to write (default: beside the journal, .bag)")
    ap.add_argument("--csv", help="per-trial CSV to write (default: beside the journal, .csv)")
    ap.add_argument("--compression", choices=("none", "bz2"), default="none")
    ap.add_argument("--force", action="store_true", help="overwrite an existing bag")
    a = ap.parse_args(argv)
    j = Path(a.journal)
    try:
        counts = export_bag(j, a.bag or j.with_suffix(".bag"), compression=a.compression, overwrite=a.force)
        n = export_csv(j, a.csv or j.with_suffix(".csv"))
    except (ExportError, ValueError, OSError) as exc:
        print(f"export: {exc}", file=sys.stderr)
        return 1
    print(f"bag: {a.bag or j.with_suffix('.bag')} ({', '.join(f'{k} {v}' for k, v in counts.items())})")
    print(f"csv: {a.csv or j.with_suffix('.csv')} ({n} trials)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
