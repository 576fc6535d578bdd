"""Debian's chromium under Playwright, launched the way the project allows (no download)."""

from __future__ import annotations

import shutil
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run",
        "--autoplay-policy=no-user-gesture-required"]


def chromium_path() -> str:
    path = shutil.which("chromium") or CHROMIUM
    if not Path(path).is_file():
        raise RuntimeError("Debian's chromium is not installed: run 'make system' as root "
                           "(apt-get install chromium)")
    return path


def launch(playwright, profile: Path, *, width: int = 1280, height: int = 900):
    """A persistent context on an empty user-data-dir ``profile``."""
    return playwright.chromium.launch_persistent_context(
        str(profile), executable_path=chromium_path(), headless=True, args=ARGS,
        viewport={"width": width, "height": height})
