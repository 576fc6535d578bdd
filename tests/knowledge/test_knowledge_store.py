"""The knowledge store: seeding, inheritance, words, places, persistence, upgrade, export."""

from __future__ import annotations

import json
import sqlite3
from datetime import UTC, datetime, timedelta

import pytest
from sqlalchemy import text

from teachbot.knowledge.schema import SCHEMA_VERSION
from teachbot.knowledge.store import KnowledgeStore, create_version_1_layout
from teachbot.knowledge.vocabulary import SEED_VOCABULARY


class Clock:
    def __init__(self) -> None:
        self.now = datetime(2026, 1, 2, 3, 4, 5, tzinfo=UTC)

    def __call__(self) -> datetime:
        self.now += timedelta(seconds=1)
        return self.now


@pytest.fixture
def store() -> KnowledgeStore:
    return KnowledgeStore("sqlite://", clock=Clock())


def test_seeded_from_vocabulary(store):
    names = set(store.concepts())
    assert {e.concept for e in SEED_VOCABULARY} <= names
    assert store.version() == SCHEMA_VERSION
    assert store.concept_for_word("كرة", "ar") == "ball"
    assert store.concept_for_word("Apples", "en") == "apple"


def test_arabic_colour_forms(store):
    assert store.word_for("red", "ar", form="masculine") == "أحمر"
    assert store.word_for("red", "ar", form="feminine") == "حمراء"
    assert store.concept_for_word("حمراء", "ar") == "red"


def test_inheritance_answers(store):
    assert store.is_a("apple", "food")
    assert store.is_a("apple", "fruit")
    assert not store.is_a("ball", "food")
    assert "apple" in store.kinds_of("fruit")
    assert "ball" not in store.kinds_of("fruit")
    props = store.properties("ball")
    assert props["shape"] == ["circle"]
    assert "playing" in props["used_for"]


def test_inherited_property_and_override(store):
    store.add_concept("kite", parents=["toy"], properties={"colour": "green"})
    props = store.properties("kite")
    assert props["used_for"] == ["playing"]  # inherited from toy
    assert props["colour"] == ["green"]
    store.add_concept("kite", properties={"colour": "red"})
    assert store.properties("kite")["colour"] == ["red"]  # single-valued: replaced
    assert "thing" not in store.concept("kite").parents


def test_learned_word_records_when_and_who(store):
    assert store.add_word("kora", "en", "ball", speaker="Sara")
    assert not store.add_word("kora", "en", "ball")  # no duplicate
    info = store.concept("ball")
    word = next(w for w in info.words if w.text == "kora")
    assert word.learned_from == "Sara"
    assert word.learned_at is not None and word.learned_at.startswith("2026-01-02")
    assert ("kora", "en", "ball") in store.learned_words()
    assert any("kora" in summary for _i, _k, summary in store.events_since(0))


def test_bad_inputs_raise_clear_errors(store):
    with pytest.raises(ValueError, match="language"):
        store.add_word("x", "fr", "ball")
    with pytest.raises(ValueError, match="unknown concept"):
        store.add_word("x", "en", "no_such_concept")
    with pytest.raises(ValueError, match="empty"):
        store.add_concept("   ")
    with pytest.raises(ValueError, match="place level"):
        store.add_place("garage", level="planet")
    with pytest.raises(ValueError, match="URL"):
        KnowledgeStore("")


def test_places_hierarchy_and_where(store):
    assert ("kitchen", "room", None) in store.places()
    store.add_place("table", parent="kitchen")
    store.set_place("table", type="ball", colour="red")
    answer = store.where_is(type="ball")
    assert answer is not None
    assert answer.chain == ("table", "kitchen")
    assert answer.source == "told"
    assert store.where_is(type="toy").object.type == "ball"  # a ball is a toy
    assert store.where_is(type="apple") is None
    with pytest.raises(ValueError, match="cycle"):
        store.add_place("kitchen", parent="table")


def test_record_object_updates_instead_of_duplicating(store):
    first = store.record_object("ball", colour="red", shape="circle", appearance_ref="a1")
    again = store.record_object("ball", colour="red", shape="circle", place="floor")
    assert first == again
    objects = store.objects(type="ball")
    assert len(objects) == 1 and objects[0].place == "floor" and objects[0].appearance_ref == "a1"


def test_transaction_is_atomic(store):
    before = store.counts()
    with pytest.raises(RuntimeError):
        with store.transaction():
            store.add_concept("gizmo", parents=["toy"])
            store.add_word("gadget", "en", "gizmo")
            raise RuntimeError("boom")
    assert not store.has_concept("gizmo")
    assert store.counts() == before


def test_file_database_wal_foreign_keys_and_restart(tmp_path):
    url = f"sqlite:///{tmp_path}/deep/folder/memory.db"
    first = KnowledgeStore(url)
    first.add_concept("gizmo", parents=["toy"], words=[("gizmo", "en")], speaker="Ali")
    first.set_place("shelf", type="gizmo")
    first.close()
    con = sqlite3.connect(tmp_path / "deep" / "folder" / "memory.db")
    assert con.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    con.close()
    second = KnowledgeStore(url)
    assert second.is_a("gizmo", "toy")
    assert second.where_is(type="gizmo").chain == ("shelf",)
    with second.transaction() as session:
        assert session.execute(text("PRAGMA foreign_keys")).scalar() == 1
    assert second.check_integrity() == []
    second.close()


def test_upgrade_from_version_1_layout(tmp_path):
    path = tmp_path / "old.db"
    con = sqlite3.connect(path)
    con.executescript(
        "CREATE TABLE schema_version (version INTEGER PRIMARY KEY);"
        "INSERT INTO schema_version VALUES (1);"
        "CREATE TABLE objects (id INTEGER PRIMARY KEY, name TEXT NOT NULL, colour TEXT, "
        "shape TEXT, place TEXT);"
        "CREATE TABLE words (word TEXT NOT NULL, language TEXT NOT NULL, meaning TEXT NOT NULL);"
        "INSERT INTO objects (name, colour, shape, place) VALUES ('Ball', 'red', 'circle', "
        "'kitchen'), ('robot', 'blue', 'square', NULL);"
        "INSERT INTO words VALUES ('kora', 'en', 'ball'), ('دمية', 'ar', 'robot');"
    )
    con.commit()
    con.close()
    store = KnowledgeStore(f"sqlite:///{path}")
    assert store.version() == SCHEMA_VERSION
    assert any("upgraded 1 -> 2" in line for line in store.upgrade_log)
    assert store.where_is(type="ball").chain == ("kitchen",)
    assert store.objects(type="robot")[0].colour == "blue"
    assert store.concept_for_word("kora", "en") == "ball"
    assert store.concept_for_word("دمية", "ar") in {"robot", "toy"}
    assert store.is_a("apple", "fruit")  # seeded during the upgrade
    assert store.check_integrity() == []
    store.close()
    # A second open is a no-op: nothing is migrated twice.
    again = KnowledgeStore(f"sqlite:///{path}")
    assert len(again.objects(type="ball")) == 1 and again.upgrade_log == []


def test_create_version_1_layout_helper_is_detected(tmp_path):
    from sqlalchemy import create_engine
    from sqlalchemy.orm import Session

    path = tmp_path / "v1.db"
    engine = create_engine(f"sqlite:///{path}")
    with Session(engine) as session, session.begin():
        create_version_1_layout(session)
    engine.dispose()
    store = KnowledgeStore(f"sqlite:///{path}")
    assert store.upgrade_log and store.version() == SCHEMA_VERSION


def test_newer_layout_is_refused(tmp_path):
    path = tmp_path / "future.db"
    KnowledgeStore(f"sqlite:///{path}").close()
    con = sqlite3.connect(path)
    con.execute(
        "INSERT INTO schema_version (version, applied_at, note) VALUES (99, '2030-01-01', '')"
    )
    con.commit()
    con.close()
    with pytest.raises(ValueError, match="version 99"):
        KnowledgeStore(f"sqlite:///{path}")


def test_export_import_round_trip(store, tmp_path):
    store.add_concept(
        "gizmo",
        parents=["toy"],
        properties={"colour": "yellow"},
        words=[("gizmo", "en"), ("أداة", "ar")],
        speaker="Sara",
    )
    store.add_place("table", parent="kitchen")
    store.record_object(
        "gizmo", colour="yellow", shape="triangle", place="table", appearance_ref="sig:1"
    )
    exported = store.export_json(tmp_path / "memory.json")
    other = KnowledgeStore("sqlite://")
    other.import_json(tmp_path / "memory.json", replace=True)
    assert json.loads(other.export_json()) == json.loads(exported)
    assert other.where_is(type="gizmo").chain == ("table", "kitchen")
    assert other.check_integrity() == []


def test_import_merge_keeps_existing(store):
    store.add_concept("gizmo", parents=["toy"])
    data = store.export_data()
    fresh = KnowledgeStore("sqlite://")
    fresh.add_concept("wug", parents=["thing"])
    added = fresh.import_data(data)
    assert added["concepts"] >= 1
    assert fresh.has_concept("wug") and fresh.is_a("gizmo", "toy")


@pytest.mark.parametrize(
    "payload",
    [
        "[]",
        '{"format": "something else"}',
        '{"format": "teachbot-memory", "schema_version": 1}',
        '{"format": "teachbot-memory", "schema_version": 2, "concepts": [{"kind": "type"}]}',
        "{not json",
    ],
)
def test_import_rejects_bad_exports(store, payload):
    before = store.counts()
    with pytest.raises(ValueError, match=r"memory|export"):
        store.import_json(payload if payload.lstrip().startswith("{") else "{" + payload + "}")
    assert store.counts() == before


def test_is_a_cycles_are_refused_and_old_ones_terminate(store):
    store.add_concept("gadget", parents=["widget"])
    with pytest.raises(ValueError, match="cycle"):
        store.add_concept("widget", parents=["gadget"])
    assert not store.is_a("widget", "gadget")
    # A cycle already in an old database (taught before the rule) still terminates.
    with store.transaction() as session:
        ids = dict(session.execute(text("SELECT name, id FROM concepts")).all())
        session.execute(
            text("INSERT INTO concept_parents (child_id, parent_id) VALUES (:c, :p)"),
            {"c": ids["widget"], "p": ids["gadget"]},
        )
    assert store.is_a("gadget", "widget") and store.is_a("widget", "gadget")
    assert store.ancestors("gadget").count("widget") == 1
    assert "gadget" in store.kinds_of("widget")


def test_ancestors_nearest_first(store):
    assert store.ancestors("apple")[:2] == ["fruit", "food"]
    assert store.ancestors("no_such_thing") == []


def test_very_long_names_are_clipped_consistently(store):
    long_name = "x" * 500
    assert store.add_concept(long_name, parents=["toy"])
    assert store.has_concept(long_name) and store.is_a(long_name, "toy")
    store.add_word("y" * 400, "en", long_name)
    assert store.concept_for_word("y" * 400, "en") == "x" * 200
    store.set_place("z" * 300, type=long_name)
    assert store.where_is(type=long_name).chain == ("z" * 200,)


def test_unopenable_database_is_a_clear_error(tmp_path):
    (tmp_path / "not_a_db.db").write_bytes(b"this is not an SQLite file" * 100)
    with pytest.raises(ValueError, match="cannot open the knowledge database"):
        KnowledgeStore(f"sqlite:///{tmp_path}/not_a_db.db")
    folder = tmp_path / "a_folder.db"
    folder.mkdir()
    with pytest.raises(ValueError, match="cannot open"):
        KnowledgeStore(f"sqlite:///{folder}")


def test_a_grown_vocabulary_reaches_an_old_database(tmp_path):
    from dataclasses import replace

    url = f"sqlite:///{tmp_path}/old.db"
    KnowledgeStore(url).close()
    grown = [
        replace(e, en=(*e.en, "footie")) if e.concept == "ball" else e for e in SEED_VOCABULARY
    ]
    grown.append(type(SEED_VOCABULARY[0])("kite", "type", ("kite",), ("طائرة ورقية",), ("toy",)))
    store = KnowledgeStore(url, vocabulary=grown)
    assert store.concept_for_word("footie", "en") == "ball"
    assert store.is_a("kite", "toy")
    assert store.learned_words() == []  # seed words are not "learned"


def test_schema_and_queries_compile_for_postgresql():
    # No PostgreSQL server here: check at least that the layout and the ORM
    # queries the store uses compile for that dialect.
    from sqlalchemy import select
    from sqlalchemy.dialects import postgresql
    from sqlalchemy.schema import CreateTable

    from teachbot.knowledge.schema import Base, Concept, ObjectRecord

    dialect = postgresql.dialect()
    ddl = [str(CreateTable(t).compile(dialect=dialect)) for t in Base.metadata.sorted_tables]
    assert any("CREATE TABLE concepts" in d for d in ddl)
    assert any("TIMESTAMP WITH TIME ZONE" in d for d in ddl)
    query = select(ObjectRecord).join(Concept).where(Concept.name.in_(["ball"]))
    assert "JOIN concepts" in str(query.compile(dialect=dialect))


def test_two_processes_worth_of_stores_share_one_file(tmp_path):
    import threading
    import time

    url = f"sqlite:///{tmp_path}/shared.db"
    first, second = KnowledgeStore(url), KnowledgeStore(url)
    holding = threading.Event()

    def slow_lesson():
        with first.transaction():
            first.add_concept("kite", parents=["toy"])
            holding.set()
            time.sleep(0.3)  # the other writer must wait (busy timeout), not fail

    worker = threading.Thread(target=slow_lesson)
    worker.start()
    holding.wait(5)
    assert second.where_is(type="kite") is None  # WAL: readers do not block
    second.add_word("kora", "en", "ball")
    worker.join()
    assert second.is_a("kite", "toy") and first.concept_for_word("kora", "en") == "ball"
    assert first.check_integrity() == []
