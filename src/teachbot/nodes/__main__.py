"""``python -m teachbot.nodes NAME``: the same as ``teachbot node NAME``, faster to start."""

import sys

from teachbot.nodes.options import main

sys.exit(main())
