"""Benchmark: inheritance queries of the semantic network, recursive SQL vs a Python walk.

Ours (:mod:`teachbot.knowledge.ontology`) asks the database with one
``WITH RECURSIVE`` query; the baseline (our first version) reads all is-a
arcs per call and walks them breadth-first in Python. Both run on the
same seeded SQLite file, grown with ``--extra`` learned concepts so the
network is bigger than the seed. Also times a whole dialogue turn, and the
memory's safety costs on ``--objects`` remembered objects: the integrity
check at open, export, a replace import, a merge import of the memory's own
export (idempotent: nothing added) and a salvage read.

Run: ``.venv/bin/python benchmarks/bench_knowledge.py [--repeats N] [--extra N] [--objects N]``
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections import deque

from sqlalchemy import select

from teachbot.knowledge import ontology
from teachbot.knowledge.schema import Concept, IsA
from teachbot.knowledge.store import KnowledgeStore
from teachbot.knowledge.store.db import preflight_sqlite


def walk_ancestors(session, name: str) -> list[str]:
    """Baseline: read every is-a arc, then walk them breadth-first in Python."""
    names = dict(session.execute(select(Concept.id, Concept.name)).all())
    parents: dict[int, list[int]] = {}
    for child, parent in session.execute(select(IsA.child_id, IsA.parent_id)).all():
        parents.setdefault(child, []).append(parent)
    ids = {n: i for i, n in names.items()}
    if name not in ids:
        return []
    seen, order, queue = {ids[name]}, [], deque(parents.get(ids[name], []))
    while queue:
        cid = queue.popleft()
        if cid not in seen:
            seen.add(cid)
            order.append(names[cid])
            queue.extend(parents.get(cid, []))
    return order


def walk_descendants(session, name: str) -> list[str]:
    """Baseline: read every is-a arc, then walk them downwards in Python."""
    names = dict(session.execute(select(Concept.id, Concept.name)).all())
    children: dict[int, list[int]] = {}
    for child, parent in session.execute(select(IsA.child_id, IsA.parent_id)).all():
        children.setdefault(parent, []).append(child)
    ids = {n: i for i, n in names.items()}
    if name not in ids:
        return []
    seen, found, queue = {ids[name]}, [], deque(children.get(ids[name], []))
    while queue:
        cid = queue.popleft()
        if cid not in seen:
            seen.add(cid)
            found.append(names[cid])
            queue.extend(children.get(cid, []))
    return sorted(found)


def median_ms(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append((time.perf_counter() - start) * 1000.0)
    return statistics.median(times)


def timed_ms(fn) -> tuple[tuple[float, float], object]:
    """(wall ms, CPU ms of this process) and the result: on a shared machine the
    CPU time is the steadier figure of single-threaded work."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = fn()
    return ((time.perf_counter() - wall) * 1e3, (time.process_time() - cpu) * 1e3), result


def transfer_rows(folder: str, n_objects: int) -> list[tuple[str, tuple[float, float], str]]:
    """Times of the safety paths on a memory of ``n_objects`` objects."""
    from pathlib import Path

    path = Path(folder) / "transfer.db"
    store = KnowledgeStore(f"sqlite:///{path}")
    data = store.export_data()
    data["objects"] = [
        {"type": "ball", "colour": f"c{i}", "shape": "circle", "place": "kitchen"}
        for i in range(n_objects)
    ]
    rows = []
    ms, added = timed_ms(lambda: store.import_data(data, replace=True))
    rows.append(("import, replace", ms, f"{added['objects']} objects"))
    ms, payload = timed_ms(lambda: store.export_json(Path(folder) / "backup.json"))
    rows.append(("export to a file (atomic)", ms, f"{len(payload) / 1e6:.1f} MB"))
    own = store.export_data()
    ms, added = timed_ms(lambda: store.import_data(own))
    rows.append(("import own export, merge", ms, f"{added['objects']} objects added"))
    store.close()
    ms, _ = timed_ms(lambda: preflight_sqlite(path, str(path)))
    rows.append(
        ("integrity check at open (quick_check)", ms, f"{path.stat().st_size / 1e6:.1f} MB file")
    )
    ms, report = timed_ms(
        lambda: KnowledgeStore.salvage_export(f"sqlite:///{path}", Path(folder) / "s.json")
    )
    rows.append(("salvage read (sound file)", ms, f"{report['read']['objects']} objects read"))
    return rows


def salvage_trials(folder: str, trials: int, seed: int = 14) -> list[tuple[int, int, int, int]]:
    """Damage one random page (never the header) of a taught memory, ``trials`` times;
    (page, rows in the sound file, rows salvaged, open refused 1/0) per trial."""
    import json
    import random
    import shutil
    import sqlite3
    from pathlib import Path

    from teachbot.knowledge.store import DamagedMemoryError

    sound = Path(folder) / "sound.db"
    store = KnowledgeStore(f"sqlite:///{sound}")
    with store.transaction():
        for i in range(300):
            store.add_concept(f"gadget{i}", parents=["toy"], words=[(f"gadgetword{i}", "en")])
            store.record_object(f"gadget{i}", colour="red", place="kitchen")
    store.close()
    con = sqlite3.connect(sound)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    page_size, pages = (
        con.execute(f"PRAGMA {p}").fetchone()[0] for p in ("page_size", "page_count")
    )
    con.close()

    def rows(data: dict) -> int:
        words = sum(len(c["words"]) for c in data["concepts"])
        arcs = sum(len(c["parents"]) for c in data["concepts"])
        return (
            len(data["concepts"])
            + words
            + arcs
            + sum(len(data[t]) for t in ("places", "objects", "events"))
        )

    total = rows(KnowledgeStore(f"sqlite:///{sound}").export_data())
    rng = random.Random(seed)
    results = []
    for trial in range(trials):
        page = rng.randint(2, pages)
        copy = Path(folder) / f"damaged{trial}.db"
        shutil.copy(sound, copy)
        with copy.open("r+b") as handle:
            handle.seek((page - 1) * page_size)
            handle.write(bytes(rng.getrandbits(8) for _ in range(page_size)))
        try:
            KnowledgeStore(f"sqlite:///{copy}").close()
            refused = 0
        except DamagedMemoryError:
            refused = 1
        out = Path(folder) / f"salvaged{trial}.json"
        KnowledgeStore.salvage_export(f"sqlite:///{copy}", out)
        results.append((page, total, rows(json.loads(out.read_text(encoding="utf-8"))), refused))
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--extra", type=int, default=300, help="learned concepts to add")
    parser.add_argument("--objects", type=int, default=20000, help="objects for the transfer rows")
    parser.add_argument("--salvage-trials", type=int, default=10, help="one damaged page each")
    parser.add_argument("--salvage-seed", type=int, default=14, help="which pages are damaged")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        url = f"sqlite:///{folder}/bench.db"
        start = time.perf_counter()
        store = KnowledgeStore(url)
        create_ms = (time.perf_counter() - start) * 1000.0
        with store.transaction():
            for i in range(args.extra):
                store.add_concept(f"toy{i}", parents=["toy" if i % 2 else "fruit"])
        store.close()
        start = time.perf_counter()
        store = KnowledgeStore(url)
        reopen_ms = (time.perf_counter() - start) * 1000.0
        n_concepts = len(store.concepts())
        with store.transaction() as session:
            ours_up = sorted(ontology.ancestors(session, "toy7"))
            base_up = sorted(walk_ancestors(session, "toy7"))
            assert ours_up == base_up, (ours_up, base_up)
            assert ontology.descendants(session, "thing") == walk_descendants(session, "thing")
            rows = [
                (
                    f"{query}('{arg}')",
                    median_ms(lambda f=ours, a=arg: f(session, a), args.repeats),
                    median_ms(lambda f=base, a=arg: f(session, a), args.repeats),
                )
                for query, ours, base, arg in (
                    ("ancestors", ontology.ancestors, walk_ancestors, "toy7"),
                    ("ancestors", ontology.ancestors, walk_ancestors, "apple"),
                    ("descendants", ontology.descendants, walk_descendants, "thing"),
                    ("descendants", ontology.descendants, walk_descendants, "fruit"),
                )
            ]
        from teachbot.dialogue.manager import DialogueManager
        from teachbot.dialogue.ports import ScriptedScene

        scene = ScriptedScene.of(("red", "circle", 0.2, 0.5), ("blue", "square", 0.8, 0.5))
        dm = DialogueManager(store, scene, motion=scene, appearance=scene)
        turn_ms = {
            utterance: median_ms(lambda u=utterance: dm.respond(u), max(20, args.repeats // 5))
            for utterance in (
                "find the red ball",
                "where is the apple?",
                "cancel",
                "ابحث عن الكرة الحمراء",
                "what fruit do you know?",
            )
        }
        store.close()
        transfer = transfer_rows(folder, args.objects)
        trials = salvage_trials(folder, args.salvage_trials, args.salvage_seed)
    print(
        f"network: {n_concepts} concepts; create+seed {create_ms:.0f} ms, reopen {reopen_ms:.1f} ms"
    )
    print("| query | ours (WITH RECURSIVE) ms | baseline (Python walk) ms | baseline / ours |")
    print("|---|---|---|---|")
    for name, ours, base in rows:
        print(f"| {name} | {ours:.3f} | {base:.3f} | {base / ours:.2f} |")
    print()
    print("| dialogue turn (warm, demo scene) | median ms |")
    print("|---|---|")
    for utterance, ms in turn_ms.items():
        print(f"| {utterance} | {ms:.2f} |")
    print()
    print(f"| memory safety path ({args.objects} objects) | wall ms | CPU ms | size |")
    print("|---|---|---|---|")
    for name, (wall, cpu), note in transfer:
        print(f"| {name} | {wall:.0f} | {cpu:.0f} | {note} |")
    print()
    print("| damaged page | rows in the sound memory | rows salvaged | share | open refused |")
    print("|---|---|---|---|---|")
    for page, total, saved, refused in trials:
        print(
            f"| {page} | {total} | {saved} | {saved / total:.1%} | {'yes' if refused else 'no'} |"
        )
    kept = sum(t[2] for t in trials) / max(1, sum(t[1] for t in trials))
    refused_n = sum(t[3] for t in trials)
    print(
        f"salvaged {kept:.1%} of rows over {len(trials)} trials; "
        f"open refused {refused_n}/{len(trials)}"
    )


if __name__ == "__main__":
    main()
