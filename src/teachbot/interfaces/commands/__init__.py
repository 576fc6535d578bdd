"""Sub-commands of the ``teachbot`` CLI, one module each.

A module here defines ``register(subparsers)`` which adds its parser and sets
``func=callable(args, settings) -> int``. Modules whose name starts with ``_``
are helpers, not commands.
"""
