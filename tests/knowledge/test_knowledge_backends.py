"""The memory on both databases it supports: an SQLite file and a real
PostgreSQL server (a throwaway cluster, see ``conftest.py``). Teaching,
export/import (merge and replace, across backends), refused imports, is-a
cycles, four writers at once and ``kill -9`` while teaching or importing."""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest
from test_knowledge_faults import IMPORT, TEACH, _kill_after, _spawn
from test_knowledge_safety import BAD_IMPORTS, taught

from teachbot.knowledge.store import ImportRefused, KnowledgeStore, KnowledgeStoreError


def _without_times(data: dict) -> dict:
    return json.loads(json.dumps(data, sort_keys=True))


def test_what_was_taught_is_there_after_reopening(store_url):
    store = taught(store_url)
    store.close()
    again = KnowledgeStore(store_url)
    assert again.concept_for_word("glorp", "en") == "ball"
    assert again.concept_for_word("كورة", "ar") == "ball"
    assert again.is_a("gizmo", "toy")
    assert again.where_is(type="gizmo").chain[0] == "shelf"
    assert again.where_is(type="ball").chain[:2] == ("table", "kitchen")
    assert again.check_integrity() == []
    again.close()


def test_own_export_merged_twice_changes_nothing(store_url):
    store = taught(store_url)
    data = store.export_data()
    before = store.counts()
    for _ in range(2):
        store.import_data(data)
    assert store.counts() == before
    assert _without_times(store.export_data()) == _without_times(data)
    store.close()


def test_an_export_restores_exactly_on_the_other_backend(store_url, tmp_path):
    source = taught(store_url)
    path = tmp_path / "backup.json"
    source.export_json(path)
    other = KnowledgeStore("sqlite://" if store_url.startswith("postgresql") else
                           f"sqlite:///{tmp_path}/other.db")
    other.import_json(path, replace=True)
    assert _without_times(other.export_data()) == _without_times(source.export_data())
    # and back: replace the original memory by the copy
    source.import_data(other.export_data(), replace=True)
    assert source.concept_for_word("glorp", "en") == "ball"
    assert source.check_integrity() == []
    source.close()
    other.close()


def test_bad_imports_are_refused_whole_and_change_nothing(store_url):
    store = taught(store_url)
    before = _without_times(store.export_data())
    for case, (data, expected) in BAD_IMPORTS.items():
        with pytest.raises(ImportRefused, match=expected):
            store.import_data(data)
        with pytest.raises(ImportRefused):  # replace: judged against an empty memory
            store.import_data(data, replace=True)
        assert _without_times(store.export_data()) == before, case
    store.close()


def test_is_a_cycles_are_refused(store_url):
    store = KnowledgeStore(store_url)
    store.add_concept("gadget", parents=["toy"])
    store.add_concept("widget", parents=["gadget"])
    with pytest.raises(KnowledgeStoreError):
        store.add_concept("gadget", parents=["widget"])
    assert store.is_a("widget", "toy") and not store.is_a("gadget", "widget")
    store.close()


def test_four_writers_at_once_lose_nothing_on_postgresql(pg_url):
    KnowledgeStore(pg_url).close()
    procs = [_spawn(TEACH, pg_url, f"w{n}x", "8") for n in range(4)]
    reported = []
    for proc in procs:
        out, _ = proc.communicate(timeout=120)
        assert proc.returncode == 0
        reported += out.split()
    store = KnowledgeStore(pg_url)
    assert len(reported) == 32 and store.check_integrity() == []
    assert all(store.is_a(name, "toy") for name in reported)
    assert store.counts()["objects"] == 32
    store.close()


def test_kill_9_while_teaching_loses_nothing_reported_on_postgresql(pg_url):
    KnowledgeStore(pg_url).close()
    rng = random.Random(15)
    reported: list[str] = []
    for run in range(2):
        proc = _spawn(TEACH, pg_url, f"k{run}x", "10000")
        reported += _kill_after(proc, rng.randint(1, 8), rng.uniform(0.0, 0.3))
    store = KnowledgeStore(pg_url)
    assert store.check_integrity() == []
    assert len(reported) >= 2
    for name in reported:
        assert store.is_a(name, "toy"), name
        assert store.concept_for_word(name.replace("x", "xw", 1), "en") == name
        assert store.where_is(type=name).chain[0] == "shelf"
    store.close()


def test_kill_9_during_an_import_is_all_or_nothing_on_postgresql(pg_url, tmp_path):
    store = KnowledgeStore(pg_url)
    data = store.export_data()
    data["objects"] = [{"type": "ball", "colour": f"c{i}", "place": "kitchen"}
                       for i in range(4000)]
    data["events"] = []
    export = tmp_path / "big.json"
    export.write_text(json.dumps(data), encoding="utf-8")
    before = store.counts()
    store.close()
    proc = _spawn(IMPORT, pg_url, str(export))
    _kill_after(proc, 1, random.Random(4).uniform(0.1, 0.4))
    store = KnowledgeStore(pg_url)
    assert store.check_integrity() == []
    assert store.counts()["objects"] in (before["objects"], before["objects"] + 4000)
    store.close()


SCRIPTS = sorted((Path(__file__).resolve().parents[2] / "examples" / "dialogues").glob("*.txt"))


def _replies(url: str, script: Path) -> list[tuple[str, str, list]]:
    from teachbot.agent.controller import Controller

    lines = [s.strip() for s in script.read_text(encoding="utf-8").splitlines()
             if s.strip() and not s.strip().startswith("#")]
    with Controller.open(url, scene="demo") as bot:
        return [(line, (t := bot.respond(line)).reply, t.to_dict()["learned"]) for line in lines]


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.stem for s in SCRIPTS])
def test_the_example_dialogues_go_the_same_on_postgresql(script, pg_url, tmp_path):
    on_sqlite = _replies(f"sqlite:///{tmp_path}/m.db", script)
    on_postgresql = _replies(pg_url, script)
    assert len(on_sqlite) >= 5
    assert any(learned for _, _, learned in on_sqlite)  # the script teaches something
    assert on_postgresql == on_sqlite
