"""Faults on a real SQLite file: ``kill -9`` while teaching, importing and exporting,
several processes writing at once, and imports mutated at random. After each:
the database passes its own checks and every step reported as done is there."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from teachbot.knowledge.store import KnowledgeStore, KnowledgeStoreError

TEACH = """
import sys
from teachbot.knowledge.store import KnowledgeStore
store = KnowledgeStore(sys.argv[1])
prefix = sys.argv[2]
for i in range(int(sys.argv[3])):
    with store.transaction():
        store.add_concept(f"{prefix}{i}", parents=["toy"], words=[(f"{prefix}w{i}", "en")])
        store.record_object(f"{prefix}{i}", colour="red", place="shelf")
    print(f"{prefix}{i}", flush=True)  # reported only after the commit
"""

IMPORT = """
import sys
from teachbot.knowledge.store import KnowledgeStore
store = KnowledgeStore(sys.argv[1])
print("start", flush=True)
print(store.import_json(sys.argv[2]), flush=True)
"""

EXPORT = """
import sys
from teachbot.knowledge.store import KnowledgeStore
store = KnowledgeStore(sys.argv[1])
i = 0
while True:
    store.add_word(f"exported{i}", "en", "ball")
    store.export_json(sys.argv[2])
    print(i, flush=True)
    i += 1
"""


def _spawn(code: str, *args: str) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2] / "src"))
    return subprocess.Popen(
        [sys.executable, "-c", code, *args], stdout=subprocess.PIPE, text=True, env=env
    )


def _kill_after(proc: subprocess.Popen, lines: int, delay: float) -> list[str]:
    """Read ``lines`` lines, wait ``delay`` s, SIGKILL; every line printed before the kill."""
    seen = [proc.stdout.readline().strip() for _ in range(lines)]  # type: ignore[union-attr]
    time.sleep(delay)
    proc.send_signal(signal.SIGKILL)
    rest, _ = proc.communicate(timeout=30)
    return [s for s in seen + rest.split() if s]


def test_kill_9_while_teaching_loses_nothing_reported(tmp_path):
    url = f"sqlite:///{tmp_path}/m.db"
    KnowledgeStore(url).close()
    rng = random.Random(14)
    reported: list[str] = []
    for run in range(2):
        proc = _spawn(TEACH, url, f"k{run}x", "10000")
        reported += _kill_after(proc, rng.randint(1, 8), rng.uniform(0.0, 0.3))
    store = KnowledgeStore(url)
    assert store.check_integrity() == []
    assert len(reported) >= 2
    for name in reported:
        assert store.is_a(name, "toy"), name
        assert store.concept_for_word(name.replace("x", "xw", 1), "en") == name
        assert store.where_is(type=name).chain[0] == "shelf"


def test_kill_9_during_an_import_is_all_or_nothing(tmp_path):
    url = f"sqlite:///{tmp_path}/m.db"
    store = KnowledgeStore(url)
    data = store.export_data()
    data["objects"] = [  # 8000 new objects: seconds of work, so the kill lands inside
        {"type": "ball", "colour": f"c{i}", "place": "kitchen"} for i in range(8000)
    ]
    data["events"] = []
    export = tmp_path / "big.json"
    export.write_text(json.dumps(data), encoding="utf-8")
    before = store.counts()
    store.close()
    proc = _spawn(IMPORT, url, str(export))
    _kill_after(proc, 1, random.Random(3).uniform(0.1, 0.5))
    store = KnowledgeStore(url)
    assert store.check_integrity() == []
    assert store.counts()["objects"] in (before["objects"], before["objects"] + 8000)


def test_kill_9_while_exporting_never_leaves_a_broken_backup(tmp_path):
    url = f"sqlite:///{tmp_path}/m.db"
    KnowledgeStore(url).close()
    backup = tmp_path / "backup.json"
    rng = random.Random(7)
    for _ in range(2):
        proc = _spawn(EXPORT, url, str(backup))
        _kill_after(proc, rng.randint(1, 3), rng.uniform(0.0, 0.2))
        data = json.loads(backup.read_text(encoding="utf-8"))  # whole, old or new
        assert data["format"] == "teachbot-memory"
    store = KnowledgeStore(url)
    assert store.check_integrity() == []
    fresh = KnowledgeStore("sqlite://")
    fresh.import_json(backup)
    assert fresh.concept_for_word("exported0", "en") == "ball"


def test_four_writers_at_once_lose_nothing(tmp_path):
    url = f"sqlite:///{tmp_path}/m.db"
    KnowledgeStore(url).close()
    procs = [_spawn(TEACH, url, f"w{n}x", "8") for n in range(4)]
    reported = []
    for proc in procs:
        out, _ = proc.communicate(timeout=120)
        assert proc.returncode == 0
        reported += out.split()
    store = KnowledgeStore(url)
    assert len(reported) == 32 and store.check_integrity() == []
    assert all(store.is_a(name, "toy") for name in reported)
    assert store.counts()["objects"] == 32


# --------------------------------------------------------------------------- fuzzed imports

_BASE: dict | None = None


def _base_export() -> dict:
    global _BASE
    if _BASE is None:
        store = KnowledgeStore("sqlite://")
        store.add_word("glorp", "en", "ball")
        store.add_place("table", parent="kitchen")
        store.record_object("ball", colour="red", place="table")
        data = store.export_data()
        data["concepts"] = [c for c in data["concepts"] if c["name"] in ("ball", "toy", "thing")]
        _BASE = data
    return json.loads(json.dumps(_BASE))


_JUNK = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.floats(),
    st.text(max_size=30),
    st.lists(st.integers(), max_size=3),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)


def _paths(data, prefix=()):
    if isinstance(data, dict):
        for key, value in data.items():
            yield (*prefix, key)
            yield from _paths(value, (*prefix, key))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            yield (*prefix, index)
            yield from _paths(value, (*prefix, index))


_TARGET = KnowledgeStore("sqlite://")
_TARGET_BEFORE = _TARGET.export_data()


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_any_mutated_import_is_taken_whole_or_refused_whole(data):
    export = _base_export()
    paths = list(_paths(export))
    for _ in range(data.draw(st.integers(1, 3))):
        path = data.draw(st.sampled_from(paths))
        node = export
        try:  # an earlier mutation may have replaced a part of this path
            for key in path[:-1]:
                node = node[key]
        except (KeyError, IndexError, TypeError):
            continue
        if (isinstance(node, dict) and path[-1] in node) or (
            isinstance(node, list) and path[-1] < len(node)
        ):
            node[path[-1]] = data.draw(_JUNK)
    try:
        with _TARGET.transaction():
            _TARGET.import_data(export)
            assert _TARGET.check_integrity() == []
            raise _Undo  # keep the target as it was for the next example
    except _Undo:
        pass
    except KnowledgeStoreError as exc:
        assert str(exc)
    assert _TARGET.export_data() == _TARGET_BEFORE


class _Undo(Exception):
    pass


# --------------------------------------------------------------------------- own export restores

_WORDS = st.one_of(
    st.text(alphabet="abcz ِ12٣-كرة", max_size=12),
    st.sampled_from(["Ball", "toy", "kitchen", "fruit", "thing", "table"]),
)
_OPS = st.lists(
    st.tuples(st.sampled_from(["concept", "word", "place", "object", "put"]), _WORDS, _WORDS),
    min_size=1,
    max_size=8,
)
_SOURCE = KnowledgeStore("sqlite://")
_RESTORED = KnowledgeStore("sqlite://")


def _apply(store: KnowledgeStore, op: str, a: str, b: str) -> None:
    if op == "concept":
        store.add_concept(a, parents=[b], properties={"colour": b}, words=[(a, "en")])
    elif op == "word":
        store.add_word(a, "ar" if any("\u0600" <= c <= "\u06ff" for c in a) else "en", "ball")
    elif op == "place":
        store.add_place(a, parent=b)
    elif op == "object":
        store.record_object(a, colour=b, place=b or None)
    else:
        store.set_place(a, type=b)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_OPS)
def test_whatever_was_taught_its_export_restores_exactly(ops):
    try:
        with _SOURCE.transaction() as session:
            for op, a, b in ops:
                savepoint = session.begin_nested()  # as its own transaction would
                try:
                    _apply(_SOURCE, op, a, b)
                    savepoint.commit()
                except KnowledgeStoreError:
                    savepoint.rollback()
            exported = _SOURCE.export_data()
            with _RESTORED.transaction():
                _RESTORED.import_data(exported, replace=True)
                assert _RESTORED.export_data() == exported
                _RESTORED.import_data(exported)  # and a merge of it adds nothing
                assert _RESTORED.export_data() == exported
                raise _Undo
    except _Undo:
        pass
