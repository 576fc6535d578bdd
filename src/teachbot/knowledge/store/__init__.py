"""The robot's persistent memory: a semantic network in any SQLAlchemy database.

:class:`KnowledgeStore` opens (and creates, seeds or upgrades) a database and
offers the questions and the updates the dialogue needs. Reads return small
frozen snapshots (:class:`ConceptInfo`, :class:`ObjectInfo`, :class:`PlaceAnswer`)
so nothing outlives its session. Every update runs in a transaction; wrap
several in ``with store.transaction():`` to make one dialogue step atomic.

Why a package: the store was one 1374-line module; it is now one module per
concern, each small enough to read at once, behind the unchanged facade, and
``from teachbot.knowledge.store import KnowledgeStore`` keeps working. A
package (rather than sibling modules of ``knowledge/``) keeps the memory's
parts together and apart from the vocabulary, the ontology queries and the
appearance files, which are used without a database.

=================  ==========================================================
module             what it holds
=================  ==========================================================
``db``             the engine, transactions, SQLite behaviour, the pre-open
                   check (not SQLite / damaged / another application's)
``migrations``     layout versions, upgrades 1 -> 2 -> 3, create on first open
``seeding``        the starting vocabulary into the network
``graph``          find-or-create steps shared by the writers
``queries``        read questions
``writes``         teaching: concepts, words, places, objects
``transfer``       JSON export and import (merge or replace)
``validation``     the import schema and its rules
``policies``       learned tables (Q-tables) kept with the memory
``salvage``        reading what is left of a damaged SQLite file
``pages``          its fallback: rows straight from SQLite's leaf pages
``core``           the sessions every API part stands on
``api_read``       the questions of the API (a small class)
``api_teach``      the updates of the API
``api_keep``       export, import, salvage, learned tables
``facade``         :class:`KnowledgeStore` = the three parts, opening, closing
=================  ==========================================================
"""

from teachbot.knowledge.store.errors import (
    DamagedMemoryError,
    ForeignDatabaseError,
    ImportRefused,
    KnowledgeStoreError,
    ReadOnlyMemoryError,
)
from teachbot.knowledge.store.facade import KnowledgeStore
from teachbot.knowledge.store.migrations import create_version_1_layout, detect_version
from teachbot.knowledge.store.records import (
    EXPORT_FORMAT,
    ROOT_CONCEPT,
    ConceptInfo,
    ObjectInfo,
    PlaceAnswer,
    WordInfo,
    normalise_word,
)

__all__ = [
    "EXPORT_FORMAT",
    "ROOT_CONCEPT",
    "ConceptInfo",
    "DamagedMemoryError",
    "ForeignDatabaseError",
    "ImportRefused",
    "KnowledgeStore",
    "KnowledgeStoreError",
    "ObjectInfo",
    "PlaceAnswer",
    "ReadOnlyMemoryError",
    "WordInfo",
    "create_version_1_layout",
    "detect_version",
    "normalise_word",
]
