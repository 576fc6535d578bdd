"""Sub-commands of ``teachbot evaluate``, one module per area (issue 11 §1).

A module here defines ``register(subparsers)`` (the area's options and help) and
``run(args, settings) -> int``: arguments -> the area's ``<Area>Params`` ->
``teachbot.evaluation.<area>.evaluate_<area>`` -> print its report as a table or
as JSON. The measuring itself lives in :mod:`teachbot.evaluation`, which neither
parses nor prints. Areas not converted yet still register from their
:mod:`teachbot.evaluation` module (see :mod:`teachbot.interfaces.commands.evaluate`).
"""
