"""A detector parameter's configured value checked against its constructor's type hint, so that
``ignore = [1, 2]`` or ``floors = 5`` is one line naming the key and what it takes, not an error
deep in judging."""

from __future__ import annotations

import types
import typing
from typing import Any

from pmwatch.detect.base import DetectorClass


def parameter_hints(cls: DetectorClass) -> dict[str, Any]:
    """The type hints of ``cls``'s constructor parameters ({} when they cannot be resolved)."""
    try:
        hints = typing.get_type_hints(cls.__init__)
    except Exception:  # a plugin's hints naming what its module does not import: unchecked
        return {}
    hints.pop("return", None)
    return hints


def fits(hint: Any, value: Any) -> bool:
    """Is a configuration ``value`` (a TOML value) of the kind ``hint`` names?"""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is Any or hint is object:
        return True
    if origin in (typing.Union, types.UnionType):
        return any(fits(a, value) for a in args if a is not type(None))
    if hint is bool:
        return isinstance(value, bool)
    if hint in (int, float):
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if hint is str:
        return isinstance(value, str)
    if origin in (list, tuple) or hint in (list, tuple):
        if not isinstance(value, (list, tuple)):
            return False
        item = args[0] if args and (origin is list or args[-1] is Ellipsis or len(set(args)) == 1) else Any
        return all(fits(item, v) for v in value)
    if origin is dict or hint is dict:
        if not isinstance(value, dict):
            return False
        key, item = args if len(args) == 2 else (Any, Any)
        return all(fits(key, k) and fits(item, v) for k, v in value.items())
    return True  # a kind the configuration cannot name: the constructor checks it


def described(hint: Any) -> str:
    """What ``hint`` takes, in the configuration's words ("a number", "a list of strings" …)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(dict.fromkeys(described(a) for a in args if a is not type(None)))
    if hint is bool:
        return "true or false"
    if hint in (int, float):
        return "a number"
    if hint is str:
        return "a string"
    if origin in (list, tuple) or hint in (list, tuple):
        return f"a list of {_plural(args[0])}" if args and args[0] is not Any else "a list"
    if origin is dict or hint is dict:
        return f"a table of {_plural(args[1])}" if len(args) == 2 and args[1] is not Any else "a table"
    return getattr(hint, "__name__", str(hint))


def _plural(hint: Any) -> str:
    return {bool: "true or false", int: "numbers", float: "numbers", str: "strings"}.get(hint, "values")
