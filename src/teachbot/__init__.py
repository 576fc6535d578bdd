"""teachbot: a robot that people teach by talking to it.

Layers, bottom to top (a module imports only from layers below it)::

    types < vision < learning < knowledge < control < robot < speech
          < language < dialogue < agent < interfaces

See ``docs/ARCHITECTURE.md``.
"""

__version__ = "0.1.0"
