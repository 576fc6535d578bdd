"""Checks of an output folder a command writes to, made before any long work."""

from __future__ import annotations

import os
from pathlib import Path


def folder_problem(out: Path, option: str = "--out") -> str | None:
    """Why ``out`` cannot be used as an output folder (new or existing), or None.

    Walks up to the nearest existing folder: a file in the way or a folder this
    process may not write to is said with what is accepted.
    """
    if out.exists() and not out.is_dir():
        return f"{option} {out} is a file; a folder (new or existing) is accepted"
    parent = out
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        return f"{option} {out}: {parent} is a file, so the folder cannot be created"
    if not os.access(parent, os.W_OK | os.X_OK):
        return f"{option} {out}: folder {parent} is not writable"
    return None
