"""The ``teachbot`` command line.

Each sub-command lives in its own module under
:mod:`teachbot.interfaces.commands` and exposes ``register(subparsers)``,
which adds a parser whose ``func`` attribute is called with the parsed
arguments and the :class:`~teachbot.config.Settings`. Modules are found
automatically, so areas of the project add commands without touching this file.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import re
import sys
from collections.abc import Sequence

from teachbot import __version__
from teachbot.config import load_settings
from teachbot.interfaces import commands


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="teachbot",
        description="teachbot: a robot you teach by talking to it.",
        epilog="Run 'teachbot COMMAND --help' for the options of one command.",
    )
    parser.add_argument("--version", action="version", version=f"teachbot {__version__}")
    parser.add_argument(
        "--config",
        metavar="TOML",
        help="settings file (defaults are built in; "
        "TEACHBOT_<SECTION>_<KEY> environment variables override both)",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{commands.__name__}.{info.name}")
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        settings = load_settings(args.config, environ=os.environ)
    except (OSError, ValueError) as exc:
        print(f"teachbot: {mask_secrets(str(exc))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    name = f"teachbot {args.command}"
    if args.command in ("chat", "serve") and not getattr(args, "machine", False) \
            and not getattr(args, "nodes", False):  # a robot of nodes: its own memory, said later
        print(f"teachbot: {memory_line(args.db, settings.knowledge.db_url)}", file=sys.stderr)
    try:
        return int(args.func(args, settings) or 0)
    except KeyboardInterrupt:
        print("teachbot: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except OSError as exc:
        # a file or folder the command needed: say which and why, not a traceback
        where = f" {exc.filename}" if exc.filename else ""
        print(f"{name}: cannot use{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_OS_ERROR
    except ValueError as exc:
        print(f"{name}: {mask_secrets(str(exc))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:  # the last line of defence against a traceback
        if os.environ.get("TEACHBOT_DEBUG"):
            raise
        print(f"{name}: internal error ({type(exc).__name__}: {mask_secrets(str(exc))}); "
              "set TEACHBOT_DEBUG=1 for the traceback and please report it", file=sys.stderr)
        return EXIT_INTERNAL


EXIT_BAD_INPUT = 2
EXIT_OS_ERROR = 74  # EX_IOERR of sysexits.h
EXIT_INTERNAL = 70  # EX_SOFTWARE of sysexits.h
_PASSWORD = re.compile(r"(?P<head>[a-z][a-z0-9+.-]*://[^/:@\s]*:)[^@/\s]+@", re.IGNORECASE)


def memory_line(given: str | None, default: str) -> str:
    """Which memory a command uses, for the user (issue 14 item 9: never silently another)."""
    url = given or default
    if url.strip() in ("sqlite://", "sqlite:///:memory:"):
        where = "a throw-away memory (lost at exit)"
    elif url.startswith("sqlite:///"):
        where = f"the memory in {url[len('sqlite:///'):]}"
    else:
        where = f"the memory at {mask_secrets(url)}"
    source = "--db" if given else "default; --db URL or TEACHBOT_KNOWLEDGE_DB_URL for another"
    return f"using {where} ({source})"


def mask_secrets(text: str) -> str:
    """``text`` with the password of any URL in it replaced by ``***``."""
    return _PASSWORD.sub(lambda m: m.group("head") + "***@", text)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
