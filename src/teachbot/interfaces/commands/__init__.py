"""Sub-commands of the ``teachbot`` CLI, one module each.

A module here defines ``register(subparsers)`` which adds its parser and sets
``func=callable(args, settings) -> int``. Modules whose name starts with ``_``
are helpers, not commands.

``teachbot --help`` imports every command module to build the parser, so a
command module imports nothing heavy at its top (numpy, OpenCV, MuJoCo,
SQLAlchemy, teachbot.vision ...): it parses, then imports the facade in
``agent``, ``evaluation`` or ``nodes`` inside the function that runs, and
prints. ``tests/interfaces/test_cli_startup.py`` checks it in a fresh process;
option choices from a heavy module use :class:`teachbot.interfaces.lazy.LazyChoices`.
"""
