"""Strict loading of frozen config dataclasses from YAML mappings and CLI overrides.

The one validation mechanism of privnav: every config (hash, scene, env, training, experiment)
is built through :func:`from_mapping` or :func:`replace_checked`. Unknown keys fail and list the
valid ones; values are type-checked against the field's annotation (``Literal`` choices
included); nested dataclasses load from nested mappings. One source of defaults: the dataclass.
This module is a leaf (standard library and PyYAML only), so ``hashes`` and ``sim`` may use it.
"""

from __future__ import annotations

import dataclasses
import re
import types
import typing
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, TypeVar

import yaml

T = TypeVar("T")


class ConfigError(ValueError):
    """A config file or override that does not match its dataclass."""


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2's floats: ``1e-4`` is a number, not the string
    ``'1e-4'`` (YAML 1.1 wants ``1.0e-4``), so ``--set ppo.learning_rate=1e-4`` means 0.0001."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def read_yaml(text: str) -> Any:
    """Parse YAML text as every privnav config is parsed (:class:`_Loader`)."""
    return yaml.load(text, Loader=_Loader)  # a SafeLoader subclass: no arbitrary objects


def _name(annotation: Any) -> str:
    if typing.get_origin(annotation) is typing.Literal:
        return " or ".join(repr(a) for a in typing.get_args(annotation))
    return getattr(annotation, "__name__", str(annotation))


def _check_value(where: str, key: str, annotation: Any, value: Any) -> Any:
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is typing.Literal:
        if value in args and type(value) in {type(a) for a in args}:
            return value
        choices = ", ".join(repr(a) for a in args)
        raise ConfigError(f"{where}: {key} must be one of {choices}; got {value!r}")
    if origin in (typing.Union, types.UnionType):
        errors = []
        for option in args:
            try:
                return _check_value(where, key, option, value)
            except ConfigError as error:
                errors.append(str(error))
        names = " or ".join(_name(a) for a in args)
        raise ConfigError(f"{where}: {key} must be {names}; got {value!r}")
    if annotation is type(None):
        if value is None:
            return None
        raise ConfigError(f"{where}: {key} must be None; got {value!r}")
    if dataclasses.is_dataclass(annotation) and isinstance(annotation, type):
        if isinstance(value, annotation):
            return value
        if not isinstance(value, Mapping):
            raise ConfigError(
                f"{where}: {key} must be a mapping of {annotation.__name__} fields; got {value!r}"
            )
        return from_mapping(annotation, value, f"{where}.{key}")
    if annotation is bool:
        if isinstance(value, bool):
            return value
        raise ConfigError(f"{where}: {key} must be true or false; got {value!r}")
    if annotation is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        raise ConfigError(f"{where}: {key} must be an integer; got {value!r}")
    if annotation is float:
        if isinstance(value, int | float) and not isinstance(value, bool):
            return float(value)
        raise ConfigError(f"{where}: {key} must be a number; got {value!r}")
    if annotation is str:
        if isinstance(value, str):
            return value
        raise ConfigError(f"{where}: {key} must be a string; got {value!r}")
    if origin in (tuple, list):
        if not isinstance(value, list | tuple):
            raise ConfigError(f"{where}: {key} must be a list; got {value!r}")
        if origin is tuple and args and args[-1] is not Ellipsis:  # fixed length, per position
            if len(value) != len(args):
                raise ConfigError(f"{where}: {key} must have {len(args)} items; got {value!r}")
            inners = list(args)
        else:
            inners = [args[0] if args else Any] * len(value)
        items = [
            _check_value(where, f"{key}[{i}]", inner, v)
            for i, (inner, v) in enumerate(zip(inners, value, strict=True))
        ]
        return tuple(items) if origin is tuple else items
    if origin in (dict, Mapping) or annotation in (dict, Mapping) or origin is typing.Union:
        if not isinstance(value, Mapping):
            raise ConfigError(f"{where}: {key} must be a mapping; got {value!r}")
        return dict(value)
    return value


def from_mapping(cls: type[T], data: Mapping[str, Any] | None, where: str | None = None) -> T:
    """Build dataclass ``cls`` from ``data``, rejecting unknown keys and ill-typed values.

    Raises:
        ConfigError: an unknown key (the message lists the valid ones) or a value of the wrong type.
    """
    where = where or cls.__name__
    data = dict(data or {})
    if not dataclasses.is_dataclass(cls):
        raise TypeError(f"from_mapping: {cls!r} is not a dataclass")
    fields = [f.name for f in dataclasses.fields(cls) if f.init]
    check_keys(where, data, fields)
    hints = typing.get_type_hints(cls)
    values = {key: _check_value(where, key, hints[key], value) for key, value in data.items()}
    try:
        return cls(**values)
    except ConfigError:
        raise
    except (TypeError, ValueError) as error:
        message = str(error)
        # the dataclass's own check usually names itself already: do not say it twice
        if not message.startswith((where, cls.__name__)):
            message = f"{where}: {message}"
        raise ConfigError(message) from error


def check_keys(where: str, given: Iterable[str], valid: Iterable[str]) -> None:
    """Fail on keys outside ``valid``, naming them and listing the valid ones.

    Raises:
        ConfigError: ``"<where>: unknown key(s) a, b; valid keys: x, y"``.
    """
    valid = list(valid)
    unknown = sorted(set(given) - set(valid))
    if unknown:
        raise ConfigError(
            f"{where}: unknown key(s) {', '.join(unknown)}; valid keys: {', '.join(valid) or '(none)'}"
        )


def replace_checked(config: T, overrides: Mapping[str, Any] | None, where: str | None = None) -> T:
    """A copy of dataclass ``config`` with nested ``overrides``, validated as :func:`from_mapping`.

    >>> import dataclasses
    >>> @dataclasses.dataclass(frozen=True)
    ... class Box:
    ...     size_m: float = 1.0
    >>> replace_checked(Box(), {"size_m": 2})
    Box(size_m=2.0)
    """
    if not overrides:
        return config
    return from_mapping(
        type(config), merge(to_mapping(config), overrides), where or type(config).__name__
    )


def merge(base: Mapping[str, Any], extra: Mapping[str, Any]) -> dict[str, Any]:
    """Nested mappings merged key by key: ``extra`` wins, sub-mappings merge recursively."""
    out = dict(base)
    for key, value in extra.items():
        current = out.get(key)
        out[key] = (
            merge(current, value)
            if isinstance(value, Mapping) and isinstance(current, Mapping)
            else value
        )
    return out


def to_mapping(config: Any) -> dict[str, Any]:
    """A plain, YAML-safe dict of a (nested) config dataclass."""

    def plain(value: Any) -> Any:
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            return {
                f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value) if f.init
            }
        if isinstance(value, Mapping):
            return {str(k): plain(v) for k, v in value.items()}
        if isinstance(value, list | tuple):
            return [plain(v) for v in value]
        return value

    result = plain(config)
    if not isinstance(result, dict):
        raise TypeError(f"to_mapping: expected a dataclass instance; got {type(config).__name__}")
    return result


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping; a missing file or a non-mapping fails with the path."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file not found: {path}")
    with path.open() as handle:
        data = read_yaml(handle.read()) or {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: the top level must be a mapping; got {type(data).__name__}")
    return data


def parse_override(text: str) -> tuple[list[str], Any]:
    """``"ppo.learning_rate=1e-4"`` → (["ppo", "learning_rate"], 0.0001), values parsed as YAML."""
    key, sep, value = text.partition("=")
    if not sep or not key:
        raise ConfigError(f"override must look like key=value or section.key=value; got {text!r}")
    return key.split("."), read_yaml(value)


def apply_overrides(data: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Apply ``section.key=value`` overrides to a nested mapping (validated later by the dataclass)."""
    result = {k: (dict(v) if isinstance(v, Mapping) else v) for k, v in data.items()}
    for text in overrides:
        path, value = parse_override(text)
        node = result
        for part in path[:-1]:
            child = node.get(part)
            node[part] = dict(child) if isinstance(child, Mapping) else {}
            node = node[part]
        node[path[-1]] = value
    return result


def field_defaults(cls: type, *names: str) -> dict[str, Any]:
    """Field defaults of a dataclass, for help texts (one source of defaults: the dataclass)."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    out = {}
    for name in names:
        field = fields[name]
        if field.default is not dataclasses.MISSING:
            out[name] = field.default
        elif field.default_factory is not dataclasses.MISSING:
            out[name] = field.default_factory()
    return out
