"""Typed figures as their ``--json`` objects: a dataclass's fields in order, nested
figures as objects, fields marked :data:`OPTIONAL` left out while None."""

from __future__ import annotations

import dataclasses
from typing import Any

OPTIONAL = {"optional": True}
"""Field metadata: leave the field out of the JSON object while its value is None."""


def optional(**kwargs: Any) -> Any:
    """A dataclass field left out of :func:`as_json` while None (default None)."""
    return dataclasses.field(default=None, metadata=OPTIONAL, **kwargs)


def as_json(value: Any) -> Any:
    """``value`` with every dataclass as a dict of its fields in order (recursively).

    Lists, tuples and dicts are copied with their items converted; anything else is
    returned as it is (numbers keep nan / inf: callers that want strict JSON say so).
    """
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out = {}
        for f in dataclasses.fields(value):
            item = getattr(value, f.name)
            if item is None and f.metadata.get("optional"):
                continue
            out[f.name] = as_json(item)
        return out
    if isinstance(value, dict):
        return {k: as_json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [as_json(v) for v in value]
    if isinstance(value, tuple):
        return tuple(as_json(v) for v in value)
    return value
