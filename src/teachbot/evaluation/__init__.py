"""Measuring the robot: one module per area, each with a parameters dataclass,
``evaluate_<area>(params, settings, *, progress=None)`` and a report dataclass
whose ``to_dict()`` is the area's ``--json`` object; plus the episode runners
and ground-truth judges (:mod:`.episodes`, :mod:`.judges`) and the data readers.

Nothing here parses arguments or prints: ``teachbot evaluate AREA`` is
:mod:`teachbot.interfaces.evaluate`.
"""
