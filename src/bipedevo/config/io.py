"""Config files: TOML in and out, --set overrides, presets, and the checks of every value."""

from __future__ import annotations

import dataclasses
import difflib
import math
import tomllib
import types
import typing
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any, Literal, TypeVar, get_args, get_origin

import tomli_w

from bipedevo.config import versions
from bipedevo.config.fields import ConfigError, merge
from bipedevo.config.sections import PRESETS, Config

T = TypeVar("T")


def _did_you_mean(name: str, options: list[str]) -> str:
    close = difflib.get_close_matches(name, options, n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _coerce(path: str, value: Any, hint: Any) -> Any:
    """value checked against the type hint; ints are accepted where floats are."""
    origin = get_origin(hint)
    if origin is Literal:
        allowed = get_args(hint)
        if value not in allowed:
            raise ConfigError(
                f"{path} = {value!r} is not allowed; choose one of {', '.join(map(repr, allowed))}"
            )
        return value
    if origin in (types.UnionType, typing.Union):
        members = [a for a in get_args(hint) if a is not type(None)]
        return _coerce(path, value, members[0])
    if origin is tuple:
        args = get_args(hint)
        if not isinstance(value, list | tuple) or len(value) != len(args):
            raise ConfigError(f"{path} = {value!r} must be a list of {len(args)} numbers")
        items = tuple(
            _coerce(f"{path}[{i}]", v, a) for i, (v, a) in enumerate(zip(value, args, strict=False))
        )
        if len(items) == 2 and items[0] >= items[1]:
            raise ConfigError(f"{path} = {list(items)} must be [low, high] with low < high")
        return items
    if hint is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{path} = {value!r} must be true or false")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{path} = {value!r} must be an integer")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{path} = {value!r} must be a number")
        if not math.isfinite(value):
            raise ConfigError(f"{path} = {value!r} must be finite")
        return float(value)
    if hint is str:
        if not isinstance(value, str):
            raise ConfigError(f"{path} = {value!r} must be a string")
        return value
    raise TypeError(f"unsupported config type {hint} at {path}")  # a bug, not user input


def _check_range(path: str, value: Any, meta: Mapping[str, Any]) -> None:
    if "range" not in meta or value is None:
        return
    lo, hi, open_lo = meta["range"]
    below = lo is not None and (value <= lo if open_lo else value < lo)
    above = hi is not None and value > hi
    if below or above:
        left = "(" if open_lo else "["
        raise ConfigError(f"{path} = {value!r} is out of range; allowed: {left}{lo}, {hi}]")


def from_dict(cls: type[T], data: Mapping[str, Any], path: str = "") -> T:
    """Build the dataclass cls from a nested mapping, validating every key and value."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path or 'config'} must be a table, got {data!r}")
    if cls is Config:
        data = versions.upgrade(data)  # an older version's defaults beneath it
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    unknown = [k for k in data if k not in fields]
    if unknown:
        key = unknown[0]
        where = f"{path}.{key}" if path else key
        raise ConfigError(
            f"unknown config key '{where}'{_did_you_mean(key, list(fields))}; "
            f"known keys here: {', '.join(fields)}"
        )
    kwargs: dict[str, Any] = {}
    for name, value in data.items():
        hint = hints[name]
        where = f"{path}.{name}" if path else name
        if dataclasses.is_dataclass(hint):
            kwargs[name] = from_dict(hint, value, where)  # type: ignore[arg-type]
        else:
            kwargs[name] = _coerce(where, value, hint)
            _check_range(where, kwargs[name], fields[name].metadata)
    obj = cls(**kwargs)
    check = getattr(obj, "_check", None)
    if check is not None:
        check()
    return obj


def to_dict(obj: Any) -> dict[str, Any]:
    """A nested plain dict of a config dataclass; None values are left out (TOML has no null)."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if value is None:
            continue
        if dataclasses.is_dataclass(value):
            out[f.name] = to_dict(value)
        elif isinstance(value, tuple):
            out[f.name] = list(value)
        else:
            out[f.name] = value
    return out


def preset_dict(name: str) -> dict[str, Any]:
    if name not in PRESETS:
        raise ConfigError(
            f"unknown preset '{name}'{_did_you_mean(name, list(PRESETS))}; presets: {', '.join(PRESETS)}"
        )
    text = resources.files("bipedevo").joinpath(f"presets/{name}.toml").read_text("utf-8")
    data = tomllib.loads(text)
    base = data.pop("extends", None)  # a preset may extend another preset
    return merge(preset_dict(base), data) if base else data


def read_file(path: str | Path, seen: tuple[Path, ...] = ()) -> dict[str, Any]:
    """A config file's table with what it extends beneath it: `extends = "NAME"` names a preset
    or another file (relative to this one), whose tables this file's keys lie over, so that a
    study's variant states only what it changes."""
    where = Path(path).resolve()
    if where in seen:
        chain = " -> ".join(str(p) for p in (*seen, where))
        raise ConfigError(f"{path}: 'extends' goes round in a circle ({chain})")
    try:
        text = where.read_text("utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read config file {path}: {exc.strerror}") from exc
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path} is not a UTF-8 text file (byte {exc.start}): TOML is UTF-8") from exc
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path} is not valid TOML: {exc}") from exc
    base = data.pop("extends", None)
    if base is None:
        return data
    if not isinstance(base, str) or not base:
        raise ConfigError(f"{path}: extends = {base!r} must name a preset or a config file")
    if base in PRESETS:
        return merge(preset_dict(base), data)
    target = where.parent / base
    if not target.exists():
        raise ConfigError(
            f"{path}: extends = {base!r} is neither a preset ({', '.join(PRESETS)}) nor a file "
            f"beside it ({target} does not exist)"
        )
    return merge(read_file(target, (*seen, where)), data)


def load(
    path: str | Path | None = None,
    preset: str | None = None,
    overrides: Mapping[str, Any] | None = None,
) -> Config:
    """The config of a file, or of a preset, with overrides laid over it, validated. A file or a
    preset that states no version is version 1 (versions.py); overrides alone build on the
    current version's defaults."""
    data: dict[str, Any] = {} if path or preset else {"version": versions.VERSION}
    if preset is not None:
        data = preset_dict(preset)
    if path is not None:
        data = merge(data, read_file(path))
    if overrides:
        data = merge(data, overrides)
    return from_dict(Config, data)


def dumps(config: Config) -> str:
    return tomli_w.dumps(to_dict(config))


def loads(text: str) -> Config:
    try:
        return from_dict(Config, tomllib.loads(text))
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"config is not valid TOML: {exc}") from exc


def parse_override(assignment: str) -> dict[str, Any]:
    """'phase1.generations=10' as the nested {'phase1': {'generations': 10}} (value in TOML)."""
    if "=" not in assignment:
        raise ConfigError(f"--set {assignment!r} must look like key.path=value")
    key, raw = assignment.split("=", 1)
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()  # a bare word such as B or oscillator
    parts = key.strip().split(".")
    nested: dict[str, Any] = {parts[-1]: value}
    for part in reversed(parts[:-1]):
        nested = {part: nested}
    return nested
