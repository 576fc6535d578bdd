"""Sub-commands of ``teachbot evaluate``, one module each.

A module here defines ``register(subparsers)`` adding e.g. ``shapes`` with
``func=callable(args, settings) -> int``, exactly like the top-level commands.
"""
