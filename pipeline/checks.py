"""Value constraints of the config schemas, checked by one generic walk of the typed config.

OmegaConf checks types; this checks values, for every schema the same way:

- every float anywhere in the tree (task, stage configs, lists, dicts) must be finite;
- a field may state a constraint in its metadata: ``count: int = positive()``,
  ``noise: float = at_least(0.0)``, ``x: list[float] = ordered_range()``;
- a dataclass may add checks that involve several fields in a ``check()`` method returning
  ``{field: reason}`` (empty when valid).

:func:`problems` yields ``(key, reason)`` with the full dotted key, which the caller turns into
the usual one-line error naming the file (``pipeline.config.validate``). This module sits at
the bottom of the layers (only the standard library and OmegaConf's ``MISSING``), so every
package's ``config.py`` can use it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any

from omegaconf import MISSING

CHECK = "hoiforge_check"
Check = Callable[[Any], "str | None"]


def constrained(check: Check, default: Any = MISSING, default_factory: Callable[[], Any] | None = None) -> Any:
    """A dataclass field whose value must pass ``check`` (a reason string when it does not)."""
    if default_factory is not None:
        return dataclasses.field(default_factory=default_factory, metadata={CHECK: check})
    return dataclasses.field(default=default, metadata={CHECK: check})


def positive(default: Any = MISSING) -> Any:
    """A number (or every number of a list) that must be > 0."""
    return constrained(_each(lambda v: None if v > 0 else f"must be > 0 (got {v})"), default)


def at_least(low: float, default: Any = MISSING) -> Any:
    """A number (or every number of a list) that must be >= ``low``."""
    return constrained(_each(lambda v: None if v >= low else f"must be >= {low} (got {v})"), default)


def in_range(low: float, high: float, low_open: bool = False, default: Any = MISSING) -> Any:
    """A number in [low, high] (or (low, high] with ``low_open``)."""

    def check(v):
        ok = (v > low if low_open else v >= low) and v <= high
        return None if ok else f"must be in {'(' if low_open else '['}{low}, {high}] (got {v})"

    return constrained(check, default)


def ordered_range(default_factory: Callable[[], Any] | None = None) -> Any:
    """A ``[low, high]`` pair with low <= high."""
    return constrained(_ordered, default_factory=default_factory)


def _ordered(v) -> str | None:
    if len(v) != 2:
        return f"expected [low, high], got {len(v)} values"
    if v[0] > v[1]:
        return f"[low, high] with low > high (got [{v[0]}, {v[1]}])"
    return None


def _each(check: Callable[[Any], str | None]) -> Check:
    def run(value):
        for v in value if isinstance(value, list | tuple) else [value]:
            if (reason := check(v)) is not None:
                return reason
        return None

    return run


def problems(obj: Any, path: str = "") -> Iterator[tuple[str, str]]:
    """``(key, reason)`` for every value of ``obj`` (a typed config) that breaks a constraint,
    depth first, in field order: what is inside a value is checked before the value itself."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            value, key = getattr(obj, f.name), _join(path, f.name)
            found = False
            for problem in problems(value, key):
                found = True
                yield problem
            check = f.metadata.get(CHECK)
            if not found and check is not None and value is not None and value != MISSING:
                reason = check(value)
                if reason is not None:
                    yield key, reason
        hook = getattr(obj, "check", None)
        if callable(hook):
            for name, reason in hook().items():
                yield _join(path, name), reason
    elif isinstance(obj, Mapping):
        for k, v in obj.items():
            yield from problems(v, _join(path, k))
    elif isinstance(obj, Sequence) and not isinstance(obj, str):
        for i, v in enumerate(obj):
            yield from problems(v, f"{path}[{i}]")
    elif isinstance(obj, float) and not math.isfinite(obj):
        yield path, f"not a finite number ({obj})"


def first_problem(obj: Any) -> tuple[str, str] | None:
    return next(problems(obj), None)


def _join(path: str, key: Any) -> str:
    return f"{path}.{key}" if path else str(key)
