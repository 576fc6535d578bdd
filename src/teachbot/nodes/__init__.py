"""The robot as separate processes on Zenoh (issue 12; seed 002's distributed robot).

Each part runs as a node (``teachbot node NAME``): ``camera``, ``perception``,
``learning``, ``knowledge``, ``dialogue``, ``motion``, ``speech``. The dialogue
node builds the ordinary :class:`~teachbot.agent.controller.Controller` over
remote proxies that implement the dialogue's ports, so the same code answers
in one process and across machines. Layer: above ``agent``, below ``interfaces``.
"""

#: Every node, in the order ``teachbot up`` starts them (the memory first).
NODE_NAMES: tuple[str, ...] = (
    "knowledge", "camera", "perception", "learning", "motion", "speech", "dialogue",
)
