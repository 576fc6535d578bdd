"""Shared test fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest

PROJECT_ROOT = Path(__file__).resolve().parents[1]
DATA_DIR = PROJECT_ROOT.parent / "shared" / "data"


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """The external evaluation data (``../shared/data`` from the project root)."""
    if not DATA_DIR.is_dir():
        raise RuntimeError(f"test data not found at {DATA_DIR}; it must sit beside the project")
    return DATA_DIR
