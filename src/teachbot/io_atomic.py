"""Writing a file so that it is either the old one or the whole new one.

:func:`atomic_write` writes to a temporary file in the same folder, syncs it,
then renames it over the target (``os.replace`` is atomic within a file
system) and syncs the folder. A full disk, a kill or a power cut during the
write leaves the previous file untouched; the temporary file is removed on
failure. Layer-neutral (standard library only), like :mod:`teachbot.config`:
every layer may use it for exports, models and reports.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        written = os.write(fd, view)
        view = view[written:]


def _sync_folder(folder: Path) -> None:
    # Makes the rename itself durable; not every platform can open a folder.
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write(
    path: str | os.PathLike[str], data: bytes | str, *, encoding: str = "utf-8"
) -> Path:
    """Replace ``path`` with ``data`` atomically (temporary file, fsync, rename).

    Parameters
    ----------
    path : path-like
        The file to write; its folder must exist.
    data : bytes or str
        The whole new content (``str`` is encoded with ``encoding``).

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    OSError
        If the folder is missing or read-only, or the disk is full; the old file
        (if any) is then unchanged and no temporary file is left behind.
    TypeError
        If ``data`` is neither bytes nor str.
    """
    if isinstance(data, str):
        payload = data.encode(encoding)
    elif isinstance(data, bytes | bytearray | memoryview):
        payload = bytes(data)
    else:
        raise TypeError(f"atomic_write takes bytes or str, got {type(data).__name__}")
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    try:
        mode = target.stat().st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    try:
        fd, temp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:  # say the file the caller asked for, not our temporary name
        raise type(exc)(exc.errno, f"cannot write {str(target)!r}: {exc.strerror}; nothing "
                        "was written") from exc
    try:
        try:
            _write_all(fd, payload)
            os.fsync(fd)
        finally:
            os.close(fd)
        os.chmod(temp_name, mode)
        os.replace(temp_name, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temp_name)
        raise
    _sync_folder(folder)
    return target
