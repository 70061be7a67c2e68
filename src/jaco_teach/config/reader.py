"""One reader for every settings file: a frozen dataclass declares the keys, one function reads a section.

A settings dataclass is the schema. Each field's type says what the file must hold (``bool``, ``int``,
``float``, ``str``, ``Optional[...]``, ``tuple[X, ...]``, a fixed ``Tuple[X, Y]``, ``Any`` for a raw
section read elsewhere, or another settings dataclass for a nested section); :func:`setting` adds what the
type cannot say (``Dict[str, X]`` reads a section of freely named entries, each an ``X``)::

    limit_margin: float = setting(10 * D2R, key="limit_margin_deg", unit="deg", to="rad", lo=0, hi=45)

- ``default`` is written once, in the dataclass's own (SI) units; a key left out takes it.
- ``key`` is the file's key when it differs from the field's name; a dotted key (``"session.n_trials"``)
  reads the field from a sub-section, so a flat dataclass can keep a sectioned file.
- ``unit`` is the unit *in the file*, shown in messages; ``to`` asks for a conversion, done once, here:
  ``deg``, ``deg/s``, ``deg/s^2`` and ``ms`` to ``rad``, ``rad/s``, ``rad/s^2`` and ``s`` (see :data:`UNITS`;
  float fields only). Without ``to`` the value is kept as written (a field that stays in degrees).
- ``lo``/``hi`` (with ``lo_open``/``hi_open``) are the accepted range in the file's unit, per entry for
  lists; ``choices`` the accepted strings; ``length``/``min_length`` the entries of a list.
- ``coerce(raw) -> raw`` runs before the type check (say, YAML's ``false`` read as the string "false");
  ``check(value) -> value`` after it, raising ``ValueError("<what was expected>")`` to refuse.
- A dataclass may define ``validate(self)`` for rules across its fields; it raises ``ValueError``.

The rules, the same for every file: a key nobody declared is refused (with a "did you mean" when one is
close); **null** means "nothing written here": a section given as null is an empty section (all its
defaults), a value may be null only where its field's type admits None (``Optional``), anywhere else it is
an error; numbers are finite, whole where the field is an ``int``, never ``true``/``false``. Every refusal
is a :class:`ConfigError` reading ``<file>:<dotted.key>: got <value>; expected <what>``.

Settings dataclasses live at module level (their field types are resolved from their module's names).
This module is the bottom of the package's layer order: it imports nothing else from jaco_teach.
"""
from __future__ import annotations

import dataclasses
import difflib
import math
import typing
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Optional

__all__ = ["ConfigError", "D2R", "UNITS", "Spec", "setting", "read_section", "check_value", "param_number", "spec_of",
           "file_key", "declared_keys"]


class ConfigError(ValueError):
    """A configuration file is missing, malformed, or holds a value out of range."""


from .units import D2R
"""Radians per degree."""

UNITS: dict[tuple[str, str], Callable[[float], float]] = {
    ("deg", "rad"): lambda v: v * D2R,
    ("deg/s", "rad/s"): lambda v: v * D2R,
    ("deg/s^2", "rad/s^2"): lambda v: v * D2R,
    ("ms", "s"): lambda v: v / 1e3,
}
"""(file unit, field unit) -> conversion: the pairs ``setting(unit=..., to=...)`` accepts."""

_META = "jaco_teach.config"


@dataclass(frozen=True)
class Spec:
    """What :func:`setting` attached to a field (see the module docstring)."""

    key: Optional[str] = None
    unit: Optional[str] = None
    to: Optional[str] = None
    lo: Optional[float] = None
    hi: Optional[float] = None
    lo_open: bool = False
    hi_open: bool = False
    choices: Optional[tuple] = None
    length: Optional[int] = None
    min_length: Optional[int] = None
    coerce: Optional[Callable[[Any], Any]] = None
    check: Optional[Callable[[Any], Any]] = None
    doc: str = ""


_PLAIN = Spec()


def setting(default: Any = dataclasses.MISSING, *, default_factory: Any = dataclasses.MISSING,
            key: Optional[str] = None, unit: Optional[str] = None, to: Optional[str] = None,
            lo: Optional[float] = None,
            hi: Optional[float] = None, lo_open: bool = False, hi_open: bool = False,
            choices: Optional[typing.Sequence[str]] = None, length: Optional[int] = None,
            min_length: Optional[int] = None, coerce: Optional[Callable[[Any], Any]] = None,
            check: Optional[Callable[[Any], Any]] = None, doc: str = "") -> Any:
    """A dataclass field carrying its file key, unit, range and choices (see the module docstring).

    Without ``default`` (and ``default_factory``) the key is required in the file.
    """
    if to is not None and (unit, to) not in UNITS:
        raise ValueError(f"no conversion from {unit!r} to {to!r}; known: {sorted(UNITS)}")
    spec = Spec(key=key, unit=unit, to=to, lo=lo, hi=hi, lo_open=lo_open, hi_open=hi_open,
                choices=tuple(choices) if choices is not None else None, length=length, min_length=min_length,
                coerce=coerce, check=check, doc=doc)
    return dataclasses.field(default=default, default_factory=default_factory, metadata={_META: spec})


def spec_of(field: dataclasses.Field) -> Spec:
    """The :class:`Spec` of a dataclass field (a plain one for fields declared without :func:`setting`)."""
    return field.metadata.get(_META, _PLAIN)


def file_key(field: dataclasses.Field) -> str:
    """The (possibly dotted) key under which ``field`` is read from the file."""
    return spec_of(field).key or field.name


# -- messages -----------------------------------------------------------------------------------------
def _show(v: Any) -> str:
    if v is None:
        return "null"
    if v is True or v is False:
        return "true" if v else "false"
    return repr(v)


def _join(prefix: str, key: str) -> str:
    if not prefix:
        return key
    return f"{prefix}{key}" if key.startswith("[") else f"{prefix}.{key}"


def _fail(where: str, key: str, raw: Any, expected: str, *, missing: bool = False) -> ConfigError:
    got = "missing" if missing else f"got {_show(raw)}"
    return ConfigError(f"{where}:{key}: {got}; expected {expected}")


def _range_text(spec: Spec) -> str:
    lo, hi = spec.lo, spec.hi
    if lo is not None and hi is not None and not spec.lo_open and not spec.hi_open:
        text = f" in {lo:g}..{hi:g}"
    else:
        parts = []
        if lo is not None:
            parts.append(f"{'>' if spec.lo_open else '>='} {lo:g}")
        if hi is not None:
            parts.append(f"{'<' if spec.hi_open else '<='} {hi:g}")
        text = (" " + " and ".join(parts)) if parts else ""
    return text + (f" ({spec.unit})" if spec.unit else "")


def _choices_text(choices: tuple) -> str:
    shown = [repr(c) for c in choices]
    return shown[0] if len(shown) == 1 else ", ".join(shown[:-1]) + " or " + shown[-1]


def _describe(tp: Any, spec: Spec) -> str:
    """What a value of type ``tp`` under ``spec`` must be, as the end of "expected ..."."""
    if _is_optional(tp):
        return _describe(_strip_optional(tp), spec) + " or null"
    if dataclasses.is_dataclass(tp):
        return "a mapping (section)"
    if tp is bool:
        return "true or false"
    if tp is int:
        return "a whole number" + _range_text(spec)
    if tp is float:
        return "a finite number" + _range_text(spec)
    if tp is str:
        return _choices_text(spec.choices) if spec.choices else "a string"
    if _is_dict(tp):
        return f"a mapping of names to {_describe(typing.get_args(tp)[1], spec)}"
    item, fixed = _sequence_args(tp)
    if item is not None or fixed is not None:
        n = spec.length if spec.length is not None else (len(fixed) if fixed is not None else None)
        if n is not None:
            count = f"{n} entries"
        elif spec.min_length is not None:
            count = f"at least {spec.min_length} entries"
        else:
            count = "entries"
        inner = _describe(item if item is not None else fixed[0], spec)
        return f"a list of {count}, each {inner}"
    return "a value"


# -- types --------------------------------------------------------------------------------------------
_hints_cache: dict[type, dict[str, Any]] = {}


def _hints(cls: type) -> dict[str, Any]:
    h = _hints_cache.get(cls)
    if h is None:
        h = typing.get_type_hints(cls)
        _hints_cache[cls] = h
    return h


def _is_optional(tp: Any) -> bool:
    return typing.get_origin(tp) is typing.Union and type(None) in typing.get_args(tp)


def _strip_optional(tp: Any) -> Any:
    args = [a for a in typing.get_args(tp) if a is not type(None)]
    return args[0] if len(args) == 1 else typing.Union[tuple(args)]


def _is_dict(tp: Any) -> bool:
    return typing.get_origin(tp) is dict and len(typing.get_args(tp)) == 2


def _sequence_args(tp: Any) -> tuple[Any, Optional[tuple]]:
    """(item type, None) for ``tuple[X, ...]``; (None, (X, Y, ...)) for a fixed tuple; (None, None) else."""
    if tp is tuple:
        return Any, None
    if typing.get_origin(tp) is not tuple:
        return None, None
    args = typing.get_args(tp)
    if len(args) == 2 and args[1] is Ellipsis:
        return args[0], None
    return None, args


# -- reading ------------------------------------------------------------------------------------------
def read_section(cls: type, data: Optional[Mapping[str, Any]], where: str, *, prefix: str = "") -> Any:
    """Read ``data`` (one section of ``where``, the file's path as shown in messages) into ``cls``.

    ``prefix`` is the section's dotted key in the file ("" = the top level). Unknown keys, wrong types,
    out-of-range values and failed ``validate`` rules raise :class:`ConfigError`.
    """
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise _fail(where, prefix or "(top level)", data, "a mapping (section)")
    plan = [(f, spec_of(f), file_key(f).split(".")) for f in dataclasses.fields(cls) if f.init]
    tree: dict[str, Any] = {}
    for _, _, parts in plan:
        node = tree
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = None
    _refuse_unknown(data, tree, where, prefix)

    hints = _hints(cls)
    values: dict[str, Any] = {}
    for f, spec, parts in plan:
        container: Mapping[str, Any] = data
        for p in parts[:-1]:
            container = container.get(p) or {}
        key = _join(prefix, ".".join(parts))
        tp = hints[f.name]
        if parts[-1] in container:
            values[f.name] = _value(tp, spec, container[parts[-1]], where, key)
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            if dataclasses.is_dataclass(tp):
                values[f.name] = read_section(tp, {}, where, prefix=key)
            else:
                raise _fail(where, key, None, _describe(tp, spec), missing=True)
    try:
        obj = cls(**values)
    except (TypeError, ValueError) as exc:  # pragma: no cover - a schema bug, not a user error
        raise ConfigError(f"{where}:{prefix or '(top level)'}: {exc}") from exc
    validate = getattr(obj, "validate", None)
    if callable(validate):
        try:
            validate()
        except ValueError as exc:
            raise ConfigError(f"{where}:{prefix}: {exc}" if prefix else f"{where}: {exc}") from None
    return obj


def _refuse_unknown(data: Mapping[str, Any], tree: Mapping[str, Any], where: str, prefix: str) -> None:
    unknown = [str(k) for k in data if k not in tree]
    if unknown:
        known = [str(t) for t in tree]

        def hint(k: str) -> str:
            close = difflib.get_close_matches(k, known, n=1, cutoff=0.5)
            return f" (did you mean '{close[0]}'?)" if close else ""
        also = "".join(f"; also unknown: {_join(prefix, k)}{hint(k)}" for k in unknown[1:])
        raise ConfigError(f"{where}:{_join(prefix, unknown[0])}: unknown key{hint(unknown[0])}{also}; "
                          f"known keys here: {', '.join(sorted(known))}")
    for k, sub in tree.items():
        if isinstance(sub, dict) and data.get(k) is not None:
            if not isinstance(data[k], Mapping):
                raise _fail(where, _join(prefix, k), data[k], "a mapping (section)")
            _refuse_unknown(data[k], sub, where, _join(prefix, k))


def _value(tp: Any, spec: Spec, raw: Any, where: str, key: str) -> Any:
    if spec.coerce is not None:
        try:
            raw = spec.coerce(raw)
        except ValueError as exc:
            raise _fail(where, key, raw, str(exc)) from None
    v = _typed(tp, spec, raw, where, key)
    if spec.check is not None:
        try:
            checked = spec.check(v)
        except ValueError as exc:
            raise _fail(where, key, raw, str(exc)) from None
        if checked is not None:
            v = checked
    return v


def _typed(tp: Any, spec: Spec, raw: Any, where: str, key: str, expected: Optional[str] = None) -> Any:
    if dataclasses.is_dataclass(tp):
        return read_section(tp, raw, where, prefix=key)
    expected = expected or _describe(tp, spec)
    if _is_optional(tp):
        return None if raw is None else _typed(_strip_optional(tp), spec, raw, where, key, expected)
    if tp is Any:
        return raw
    if raw is None:
        raise _fail(where, key, raw, expected)
    if tp is bool:
        if raw is True or raw is False:
            return raw
        raise _fail(where, key, raw, expected)
    if tp is int or tp is float:
        return _number(tp is int, spec, raw, where, key, expected)
    if tp is str:
        if not isinstance(raw, str) or (spec.choices is not None and raw not in spec.choices):
            raise _fail(where, key, raw, expected)
        return raw
    if _is_dict(tp):
        if not isinstance(raw, Mapping):
            raise _fail(where, key, raw, expected)
        inner = dataclasses.replace(spec, coerce=None, check=None)
        return {str(k): _typed(typing.get_args(tp)[1], inner, v, where, _join(key, str(k))) for k, v in raw.items()}
    item, fixed = _sequence_args(tp)
    if item is not None or fixed is not None:
        return _sequence(item, fixed, spec, raw, where, key, expected)
    raise ConfigError(f"{where}:{key}: the reader cannot read a field of type {tp!r}")  # pragma: no cover


def _number(integer: bool, spec: Spec, raw: Any, where: str, key: str, expected: str) -> Any:
    if isinstance(raw, bool) or not isinstance(raw, (int, float)) or not math.isfinite(raw):
        raise _fail(where, key, raw, expected)
    if integer and int(raw) != raw:
        raise _fail(where, key, raw, expected)
    lo, hi = spec.lo, spec.hi
    if (lo is not None and (raw < lo or (spec.lo_open and raw == lo))) or \
            (hi is not None and (raw > hi or (spec.hi_open and raw == hi))):
        raise _fail(where, key, raw, expected)
    if integer:
        if spec.to is not None:  # pragma: no cover - a schema bug: an int field cannot hold converted units
            raise TypeError(f"{key}: converted to {spec.to!r}, so its field must be a float")
        return int(raw)
    v = float(raw)
    conv = UNITS.get((spec.unit, spec.to)) if spec.to is not None else None
    return conv(v) if conv else v


def _sequence(item: Any, fixed: Optional[tuple], spec: Spec, raw: Any, where: str, key: str, expected: str) -> tuple:
    if not isinstance(raw, (list, tuple)):
        raise _fail(where, key, raw, expected)
    n = spec.length if spec.length is not None else (len(fixed) if fixed is not None else None)
    if (n is not None and len(raw) != n) or (spec.min_length is not None and len(raw) < spec.min_length):
        raise _fail(where, key, raw, expected)
    # the range, unit and choices apply to each entry; the count was checked above
    inner = dataclasses.replace(spec, length=None, min_length=None, coerce=None, check=None)
    return tuple(_typed(item if item is not None else fixed[i], inner, x, where, f"{key}[{i}]")
                 for i, x in enumerate(raw))


def param_number(v: Any) -> Any:
    """A ROS parameter typed as text on a command line (``_timeout:=10``, ``"2.5"``) as the int or float it
    spells; any other value unchanged, for :func:`check_value` to accept or refuse with its message."""
    if isinstance(v, str):
        try:
            return float(v) if any(c in v for c in ".eE") else int(v)
        except ValueError:
            return v
    return v


def check_value(cls: type, name: str, raw: Any, where: str) -> Any:
    """Check one value for field ``name`` of ``cls`` as if it stood in the file ``where`` (converted)."""
    f = next(f for f in dataclasses.fields(cls) if f.name == name)
    return _value(_hints(cls)[name], spec_of(f), raw, where, file_key(f))


def declared_keys(cls: type, prefix: str = "") -> list[str]:
    """Every dotted file key ``cls`` reads, nested sections expanded (``torque.kp``, ``session.n_trials``)."""
    out: list[str] = []
    hints = _hints(cls)
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        key = _join(prefix, file_key(f))
        tp = hints[f.name]
        out.extend(declared_keys(tp, key) if dataclasses.is_dataclass(tp) else [key])
    return out
