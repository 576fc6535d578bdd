"""Issue 14, the memory's part: nothing lost on import or export, damaged and foreign
databases refused, bad imports refused whole with a report of what was wrong."""

from __future__ import annotations

import errno
import hashlib
import json
import sqlite3
from datetime import UTC, datetime, timedelta
from pathlib import Path

import pytest

from teachbot import io_atomic
from teachbot.knowledge.store import (
    DamagedMemoryError,
    ForeignDatabaseError,
    ImportRefused,
    KnowledgeStore,
    KnowledgeStoreError,
)


class Clock:
    def __init__(self) -> None:
        self.now = datetime(2026, 3, 4, 5, 6, 7, tzinfo=UTC)

    def __call__(self) -> datetime:
        self.now += timedelta(seconds=1)
        return self.now


def taught(url: str = "sqlite://") -> KnowledgeStore:
    """A memory with learned words on built-in and new concepts, places, objects, events."""
    store = KnowledgeStore(url, clock=Clock())
    store.add_word("glorp", "en", "ball", speaker="Sara")  # "find the red glorp" -> "ball"
    store.add_word("كورة", "ar", "ball", speaker="Sara")
    store.add_concept("ball", properties={"used_for": "throwing"})
    store.add_concept(
        "gizmo", parents=["toy"], words=[("gizmo", "en")], properties={"colour": "yellow"}
    )
    store.add_place("table", parent="kitchen")
    store.record_object("ball", colour="red", shape="circle", place="table", appearance_ref="a:1")
    store.set_place("shelf", type="gizmo")
    store.save_policy("tracking", [[0.0, 1.5], [2.0, -1.0]], {"episodes": 40})
    return store


def sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


# --------------------------------------------------------------------------- (1), (2) merge


def test_merge_import_keeps_learned_words_and_properties_of_known_concepts():
    source = taught()
    fresh = KnowledgeStore("sqlite://")
    added = fresh.import_data(source.export_data())
    assert fresh.concept_for_word("glorp", "en") == "ball"
    assert fresh.concept_for_word("كورة", "ar") == "ball"
    assert ("glorp", "en", "ball") in fresh.learned_words()
    assert "throwing" in fresh.properties("ball")["used_for"]
    assert fresh.is_a("gizmo", "toy") and fresh.properties("gizmo")["colour"] == ["yellow"]
    assert fresh.where_is(type="ball").chain == ("table", "kitchen")
    assert fresh.load_policy("tracking") == ([[0.0, 1.5], [2.0, -1.0]], {"episodes": 40})
    assert added["words"] >= 3 and added["objects"] == 2


def test_merge_import_of_own_export_twice_changes_nothing():
    store = taught()
    data = store.export_data()
    before = store.counts()
    for _ in range(2):
        added = store.import_data(data)
        assert store.counts() == before
        assert added["objects"] == added["events"] == added["words"] == 0
    assert store.export_data() == data


def test_merge_into_a_fresh_memory_twice_equals_once():
    data = taught().export_data()
    fresh = KnowledgeStore("sqlite://")
    fresh.import_data(data)
    once = fresh.counts()
    fresh.import_data(data)
    assert fresh.counts() == once
    assert once["objects"] == 2 and once["learning_events"] == len(data["events"])


def test_merge_keeps_the_memorys_own_learned_value_and_takes_the_newer_place():
    source = taught()
    target = KnowledgeStore("sqlite://", clock=Clock())
    target.add_concept("gizmo", parents=["toy"], properties={"colour": "green"})
    target.record_object("ball", colour="red", shape="circle", place="floor")
    # the source's ball was placed later (its clock ran on): its place wins
    data = source.export_data()
    for item in data["objects"]:
        item["place_at"] = "2027-01-01T00:00:00+00:00"
    added = target.import_data(data)
    assert target.properties("gizmo")["colour"] == ["green"]  # learned here: kept
    assert added["conflicts"] == 1
    assert len(target.objects(type="ball")) == 1
    assert target.where_is(type="ball").chain == ("table", "kitchen")


# --------------------------------------------------------------------------- (3) atomic writes


def test_atomic_write_replaces_whole_and_keeps_the_mode(tmp_path):
    path = tmp_path / "report.txt"
    path.write_text("old")
    path.chmod(0o640)
    io_atomic.atomic_write(path, "new ✓")
    assert path.read_text(encoding="utf-8") == "new ✓"
    assert path.stat().st_mode & 0o777 == 0o640
    io_atomic.atomic_write(path, b"\x00bytes")
    assert path.read_bytes() == b"\x00bytes"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.txt"]
    with pytest.raises(TypeError, match="bytes or str"):
        io_atomic.atomic_write(path, 3)  # type: ignore[arg-type]
    with pytest.raises(FileNotFoundError):
        io_atomic.atomic_write(tmp_path / "missing" / "x.txt", "x")


def _fill(folder: Path) -> None:
    """Use up a small file system: write until it is full."""
    with (folder / "filler").open("wb", buffering=0) as handle:
        try:
            while True:
                handle.write(b"\0" * 4096)
        except OSError as exc:
            assert exc.errno == errno.ENOSPC


@pytest.fixture
def full_disk(tmp_path, monkeypatch):
    """A folder on a full disk: a real 1 MB tmpfs when this user may mount one
    (root, as in CI), else a write that fails with ENOSPC half-way (a seam)."""
    import subprocess

    mount = tmp_path / "tmpfs"
    mount.mkdir()
    real = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mount)],
        capture_output=True,
        check=False,
    )
    state = {"full": False, "real": real.returncode == 0}

    def fill() -> None:
        state["full"] = True
        if state["real"]:
            _fill(mount)

    if not state["real"]:
        original = io_atomic._write_all

        def failing(fd: int, data: bytes) -> None:
            if not state["full"]:
                original(fd, data)
                return
            original(fd, data[: len(data) // 2])
            raise OSError(errno.ENOSPC, "No space left on device")

        monkeypatch.setattr(io_atomic, "_write_all", failing)
    yield mount, fill
    if state["real"]:
        subprocess.run(["umount", str(mount)], check=False)


def test_export_on_a_full_disk_leaves_the_old_backup_intact(full_disk):
    folder, fill = full_disk
    store = taught()
    backup = folder / "memory.json"
    store.export_json(backup)
    old = backup.read_bytes()
    for i in range(300):  # the new export is bigger than the old one
        store.add_word(f"extraword{i}", "en", "ball")
    fill()
    with pytest.raises(OSError) as failed:
        store.export_json(backup)
    assert failed.value.errno == errno.ENOSPC
    assert backup.read_bytes() == old
    assert json.loads(old)["format"] == "teachbot-memory"
    assert not [p for p in folder.iterdir() if p.name.endswith(".tmp")]


# --------------------------------------------------------------------------- (5) damage


def _damaged_copy(tmp_path: Path) -> tuple[Path, KnowledgeStore]:
    path = tmp_path / "memory.db"
    store = taught(f"sqlite:///{path}")
    for i in range(40):
        store.add_concept(f"thing{i:03d}", parents=["toy"], words=[(f"wug{i:03d}", "en")])
    store.close()
    con = sqlite3.connect(path)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    query = "SELECT rootpage FROM sqlite_master WHERE name = 'learning_events'"
    root = con.execute(query).fetchone()[0]
    page = con.execute("PRAGMA page_size").fetchone()[0]
    con.close()
    with path.open("r+b") as handle:  # the header (page 1) stays intact
        handle.seek((root - 1) * page)
        handle.write(b"\xff" * page)
    return path, store


def test_a_damaged_database_is_refused_and_not_written_into(tmp_path):
    path, _ = _damaged_copy(tmp_path)
    before = sha(path)
    with pytest.raises(DamagedMemoryError, match="damaged") as refused:
        KnowledgeStore(f"sqlite:///{path}")
    assert "salvage" in str(refused.value) and refused.value.problems
    assert sha(path) == before
    assert isinstance(refused.value, ValueError)  # the command line's one-line error path


def test_salvage_writes_what_is_readable_and_it_imports(tmp_path):
    path, _ = _damaged_copy(tmp_path)
    before = sha(path)
    out = tmp_path / "salvaged.json"
    report = KnowledgeStore.salvage_export(f"sqlite:///{path}", out)
    assert sha(path) == before
    assert "learning_events" in report["unreadable"]
    assert report["read"]["words"] > 40 and report["read"]["objects"] == 2
    fresh = KnowledgeStore(f"sqlite:///{tmp_path}/new.db")
    fresh.import_json(out)
    assert fresh.concept_for_word("glorp", "en") == "ball"
    assert fresh.concept_for_word("wug039", "en") == "thing039"
    assert fresh.where_is(type="ball").chain == ("table", "kitchen")
    assert fresh.load_policy("tracking") is not None
    assert fresh.check_integrity() == []
    with pytest.raises(KnowledgeStoreError, match="SQLite"):
        KnowledgeStore.salvage_export("sqlite://", out)


# --------------------------------------------------------------------------- (6) foreign


def test_another_applications_database_is_refused_untouched(tmp_path):
    path = tmp_path / "invoices.db"
    con = sqlite3.connect(path)
    con.execute("CREATE TABLE invoices (id INTEGER PRIMARY KEY, total REAL)")
    con.execute("INSERT INTO invoices (total) VALUES (9.5)")
    con.commit()
    con.close()
    before = sha(path)
    with pytest.raises(ForeignDatabaseError, match="another application") as refused:
        KnowledgeStore(f"sqlite:///{path}")
    assert "invoices" in str(refused.value)
    assert sha(path) == before
    con = sqlite3.connect(path)
    tables = [r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")]
    assert tables == ["invoices"]
    assert con.execute("PRAGMA journal_mode").fetchone()[0] != "wal"
    con.close()


# --------------------------------------------------------------------------- URLs


@pytest.mark.parametrize("url", ["notaurl", ":memory:", "sqlite:", "", "   "])
def test_bad_urls_say_what_is_accepted(url):
    with pytest.raises(KnowledgeStoreError, match="accepted"):
        KnowledgeStore(url)


def test_a_password_in_the_url_is_never_shown():
    with pytest.raises(KnowledgeStoreError) as refused:
        KnowledgeStore("postgresql+psycopg://robot:s3cret-pw@127.0.0.1:1/memory")
    assert "s3cret-pw" not in str(refused.value)


def test_an_uncreatable_folder_is_a_clear_error(tmp_path):
    (tmp_path / "a_file").write_text("x")
    with pytest.raises(KnowledgeStoreError, match="cannot create its folder"):
        KnowledgeStore(f"sqlite:///{tmp_path}/a_file/sub/memory.db")


# --------------------------------------------------------------------------- policies


def test_policies_round_trip_replace_and_refuse_bad_tables(tmp_path):
    url = f"sqlite:///{tmp_path}/p.db"
    store = KnowledgeStore(url)
    assert store.load_policy("tracking") is None
    store.save_policy("tracking", [[1, 2], [3, 4.5]])
    store.save_policy("tracking", [[0.5]], {"alpha": 0.1})
    store.close()
    again = KnowledgeStore(url)
    assert again.load_policy("tracking") == ([[0.5]], {"alpha": 0.1})
    for bad in ([], [[float("nan")]], [["x"]], "table", [[True]], [5]):
        with pytest.raises(KnowledgeStoreError, match="policy table"):
            again.save_policy("bad", bad)  # type: ignore[arg-type]
    with pytest.raises(KnowledgeStoreError, match="policy name"):
        again.save_policy("", [[1.0]])
    with pytest.raises(KnowledgeStoreError, match="meta"):
        again.save_policy("x", [[1.0]], {"f": object()})
    assert again.load_policy("bad") is None


def test_a_layout_2_database_is_upgraded_to_3_keeping_everything(tmp_path):
    path = tmp_path / "v2.db"
    store = taught(f"sqlite:///{path}")
    words = store.learned_words()
    store.close()
    con = sqlite3.connect(path)
    con.execute("DROP TABLE policies")
    con.execute("DELETE FROM schema_version WHERE version = 3")
    con.execute(
        "INSERT INTO schema_version (version, applied_at, note) VALUES (2, '2026-01-01', '')"
    )
    con.commit()
    con.close()
    again = KnowledgeStore(f"sqlite:///{path}")
    assert "upgraded 2 -> 3 (policies table)" in again.upgrade_log
    assert again.version() == 3 and again.learned_words() == words
    again.save_policy("tracking", [[1.0]])
    assert again.check_integrity() == []


# --------------------------------------------------------------------------- (10) validation


def _export(**sections) -> dict:
    return {"format": "teachbot-memory", "schema_version": 3, **sections}


BAD_IMPORTS = {
    "unknown kind": (
        _export(concepts=[{"name": "wug", "kind": "spaceship"}]),
        r"concepts\[\d\]\.kind.*spaceship.*accepted: thing, type",
    ),
    "kind null": (_export(concepts=[{"name": "wug", "kind": None}]), r"kind: Expected .*null"),
    "language klingon": (
        _export(
            concepts=[
                {"name": "wug", "kind": "type", "words": [{"text": "wug", "language": "klingon"}]}
            ]
        ),
        r"words\[0\]\.language.*klingon.*accepted: en, ar",
    ),
    "empty name": (_export(concepts=[{"name": "  ", "kind": "type"}]), r"name is empty"),
    "numeric name": (_export(concepts=[{"name": "12 345", "kind": "type"}]), r"only a number"),
    "arabic numeric name": (_export(places=[{"name": "١٢٣"}]), r"only a number"),
    "over-long word": (
        _export(
            concepts=[
                {"name": "wug", "kind": "type", "words": [{"text": "w" * 50_000, "language": "en"}]}
            ]
        ),
        r"50000 characters long \(at most 200",
    ),
    "duplicate word": (
        _export(
            concepts=[
                {
                    "name": "wug",
                    "kind": "type",
                    "words": [{"text": "Wug", "language": "en"}, {"text": "wug", "language": "en"}],
                }
            ]
        ),
        r"'wug' \(en\) is listed twice",
    ),
    "duplicate concept": (
        _export(concepts=[{"name": "wug", "kind": "type"}, {"name": "wug", "kind": "type"}]),
        r"listed twice",
    ),
    "is-a cycle": (
        _export(
            concepts=[
                {"name": "wug", "kind": "type", "parents": ["zib"]},
                {"name": "zib", "kind": "type", "parents": ["wug"]},
            ]
        ),
        r"is-a cycle: (wug is a zib is a wug|zib is a wug is a zib)",
    ),
    "is-a cycle with the memory": (
        _export(concepts=[{"name": "toy", "kind": "category", "parents": ["ball"]}]),
        r"is-a cycle",
    ),
    "place cycle": (
        _export(places=[{"name": "attic", "parent": "loft"}, {"name": "loft", "parent": "attic"}]),
        r"place cycle",
    ),
    "colour as an object": (
        _export(objects=[{"type": "ball", "colour": {"r": 255, "g": 0, "b": 0}}]),
        r"objects\[0\]\.colour: Expected `str \| null`, got `object`",
    ),
    "unknown parent": (
        _export(concepts=[{"name": "wug", "kind": "type", "parents": ["nosuch"]}]),
        r"parent 'nosuch' is neither in the export nor known",
    ),
    "object of an unknown type": (_export(objects=[{"type": "nosuch"}]), r"object type 'nosuch'"),
    "object at an unlisted place": (
        _export(objects=[{"type": "ball", "place": "mars"}]),
        r"place 'mars' is not in the export",
    ),
    "bad time": (
        _export(events=[{"at": "yesterday", "kind": "word", "summary": "x"}]),
        r"'yesterday' is not an ISO 8601 time",
    ),
    "unknown field": (_export(places=[{"name": "attic", "colour": "red"}]), r"unknown field"),
    "unknown section": (_export(robots=[]), r"unknown section"),
    "section not a list": (_export(concepts={"name": "wug"}), r"concepts must be a list"),
    "policy with nan": (
        _export(policies=[{"name": "q", "table": [[1.0, float("nan")]]}]),
        r"policies\[0\].*finite",
    ),
}


@pytest.fixture(scope="module")
def shared_memory() -> KnowledgeStore:
    # One memory for all refusal cases: each case checks it is unchanged.
    return taught()


@pytest.mark.parametrize("case", BAD_IMPORTS, ids=list(BAD_IMPORTS))
def test_bad_imports_are_refused_whole_with_a_clear_report(case, shared_memory):
    data, expected = BAD_IMPORTS[case]
    store = shared_memory
    before = store.export_data()
    good = before["concepts"][-1] | {"name": "newthing", "words": [], "parents": ["toy"]}
    if isinstance(data.get("concepts", []), list):  # a good record beside is not kept either
        data = data | {"concepts": [good, *data.get("concepts", [])]}
    with pytest.raises(ImportRefused, match=expected) as refused:
        store.import_data(data)
    assert "nothing was changed" in str(refused.value)
    assert store.export_data() == before
    with pytest.raises(ImportRefused):
        store.import_data(data, replace=True)
    assert store.export_data() == before


def test_every_problem_is_listed_not_only_the_first():
    data = _export(
        concepts=[{"name": "", "kind": "type"}, {"name": "7", "kind": "type"}],
        places=[{"name": "a", "parent": "b"}, {"name": "b", "parent": "a"}],
    )
    with pytest.raises(ImportRefused) as refused:
        KnowledgeStore("sqlite://").import_data(data)
    assert len(refused.value.problems) == 3


def test_a_layout_2_export_still_imports():
    data = taught().export_data()
    data["schema_version"] = 2
    del data["policies"]
    fresh = KnowledgeStore("sqlite://")
    fresh.import_data(data, replace=True)
    assert fresh.concept_for_word("glorp", "en") == "ball"


def _objects_memory(path: Path, n: int) -> KnowledgeStore:
    store = KnowledgeStore(f"sqlite:///{path}")
    data = store.export_data()
    data["objects"] = [{"type": "ball", "colour": f"c{i}", "place": "kitchen"} for i in range(n)]
    store.import_data(data, replace=True)
    return store


def _damage_root(path: Path, table: str) -> None:
    con = sqlite3.connect(path)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    root = con.execute("SELECT rootpage FROM sqlite_master WHERE name = ?", (table,)).fetchone()[0]
    size = con.execute("PRAGMA page_size").fetchone()[0]
    con.close()
    with path.open("r+b") as handle:
        handle.seek((root - 1) * size)
        handle.write(b"\xff" * size)


def test_salvage_reads_leaf_pages_under_a_damaged_root(tmp_path):
    path = tmp_path / "m.db"
    store = _objects_memory(path, 400)
    sound = sorted((o["colour"], o["place"]) for o in store.export_data()["objects"])
    store.close()
    _damage_root(path, "objects")  # an interior page: every query on objects fails
    report = KnowledgeStore.salvage_export(f"sqlite:///{path}", tmp_path / "s.json")
    salvaged = json.loads((tmp_path / "s.json").read_text(encoding="utf-8"))["objects"]
    assert sorted((o["colour"], o["place"]) for o in salvaged) == sound
    assert any("leaf pages" in line for line in report["unreadable"]["objects"])


def test_salvage_does_not_bring_back_deleted_rows(tmp_path):
    path = tmp_path / "m.db"
    store = _objects_memory(path, 400)
    store.record_object("ball", colour="kept", place="kitchen")
    store.close()
    con = sqlite3.connect(path)
    con.execute("PRAGMA secure_delete = OFF")  # freed pages keep the old rows (many builds)
    con.execute("DELETE FROM objects WHERE colour != 'kept'")
    con.commit()
    assert con.execute("PRAGMA freelist_count").fetchone()[0] > 0
    con.close()
    _damage_root(path, "objects")
    KnowledgeStore.salvage_export(f"sqlite:///{path}", tmp_path / "s.json")
    salvaged = json.loads((tmp_path / "s.json").read_text(encoding="utf-8"))["objects"]
    assert not [o for o in salvaged if o["colour"] != "kept"]


@pytest.mark.parametrize("where", [0.3, 0.6])
def test_whatever_salvage_saves_imports_into_a_new_memory(tmp_path, where):
    # a garbled page can decode as rows with null names or unknown kinds; the
    # salvage drops those, so its export always imports (found flaky in the CLI test)
    path = tmp_path / "m.db"
    with KnowledgeStore(f"sqlite:///{path}") as store:
        for i in range(300):
            store.record_object(type="ball", colour="red" if i % 2 else "blue")
            if i % 30 == 0:
                store.add_word(f"glorp{i // 30}", "en", "ball")
    size = path.stat().st_size
    with path.open("r+b") as handle:
        for step in range(3):  # three spots of damage around the chosen place
            handle.seek(int(size * where) // 4096 * 4096 + 100 + step * 1500)
            handle.write(bytes((i * 37 + step) % 256 for i in range(200)))
    out = tmp_path / "saved.json"
    report = KnowledgeStore.salvage_export(f"sqlite:///{path}", out)
    saved = json.loads(out.read_text(encoding="utf-8"))
    with KnowledgeStore(f"sqlite:///{tmp_path / 'new.db'}") as fresh:
        fresh.import_json(out)
        assert len(fresh.export_data()["objects"]) == len(saved["objects"])
    assert set(report) >= {"read", "dropped"}


def test_salvage_drops_rows_a_garbled_page_decoded_wrongly():
    from teachbot.knowledge.store import salvage

    def concept(name, kind="type", parents=(), words=()):
        return {"name": name, "kind": kind, "origin": "seed", "created_at": None,
                "created_by": None, "parents": list(parents), "properties": [],
                "words": list(words)}

    word = {"text": "glorp", "language": "en", "form": "synonym", "is_synonym": True,
            "origin": "dialogue", "learned_at": None, "learned_from": None}
    data = {"concepts": [concept("ball", words=[word, {**word, "text": None}]),
                         concept(None), concept("gizmo", kind="klingon"),
                         concept("toy", parents=["gizmo", "ball"])],
            "places": [{"name": "shelf", "level": "spot", "origin": "seed", "parent": "lost"}],
            "objects": [{"id": 1, "type": "ball", "colour": "red", "place": "shelf",
                         "place_source": "told", "place_at": None},
                        {"id": 2, "type": "gizmo", "colour": "red", "place": None,
                         "place_source": None, "place_at": None}],
            "events": [], "policies": []}
    report = salvage.SalvageReport()
    kept = salvage._well_formed(data, report)
    assert [c["name"] for c in kept["concepts"]] == ["ball", "toy"]
    assert [w["text"] for w in kept["concepts"][0]["words"]] == ["glorp"]
    assert kept["concepts"][1]["parents"] == ["ball"]
    assert [o["id"] for o in kept["objects"]] == [1] and kept["places"][0]["parent"] is None
    assert report.dropped == {"words": 1, "concepts": 2, "objects": 1}
