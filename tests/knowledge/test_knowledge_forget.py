"""Forgetting and renaming what the robot learned, on SQLite and PostgreSQL:
the memory is read back after reopening, refused edits change nothing, and
each edit is logged and survives its own export and re-import."""

from __future__ import annotations

import pytest

from teachbot.knowledge.store import KnowledgeStore, KnowledgeStoreError


def _taught(url: str) -> tuple[KnowledgeStore, int, int]:
    store = KnowledgeStore(url)
    store.add_concept("gizmo", parents=["toy"], words=[("gizmo", "en"), ("أداة", "ar")])
    store.add_word("glorp", "en", "ball")
    ball = store.record_object("ball", colour="red", shape="circle", place="table")
    cup = store.record_object("cup", colour="blue", shape="square")
    return store, ball, cup


def test_forget_object_is_gone_after_reopening(store_url):
    store, ball, cup = _taught(store_url)
    before = store.counts()
    gone = store.forget_object(ball, speaker="ana")
    assert (gone.id, gone.type, gone.colour, gone.place) == (ball, "ball", "red", "table")
    store.close()
    again = KnowledgeStore(store_url)
    assert [o.id for o in again.objects()] == [cup]
    assert again.where_is(type="ball") is None or not again.where_is(type="ball").chain
    assert again.counts()["objects"] == before["objects"] - 1
    assert again.concept_for_word("glorp", "en") == "ball"  # the concept stays
    assert any("forgot object: ball (red, circle)" in s for _, _, s in again.events_since(0))
    assert again.check_integrity() == []
    again.close()


def test_rename_object_changes_its_type_and_keeps_the_rest(store_url):
    store, ball, cup = _taught(store_url)
    renamed = store.rename_object(ball, "Bouncer")
    assert (renamed.id, renamed.type, renamed.colour, renamed.place) == (
        ball, "bouncer", "red", "table")
    store.close()
    again = KnowledgeStore(store_url)
    by_id = {o.id: o for o in again.objects()}
    assert by_id[ball].type == "bouncer" and by_id[cup].type == "cup"
    assert again.where_is(type="bouncer").chain[0] == "table"
    assert again.objects(type="ball") == []
    # the export of the edited memory restores exactly
    data = again.export_data()
    fresh = KnowledgeStore("sqlite://")
    fresh.import_data(data, replace=True)
    assert {o.id: o.type for o in fresh.objects()} == {o.id: o.type for o in again.objects()}
    fresh.close()
    again.close()


def test_forget_and_rename_learned_words(store_url):
    store, _, _ = _taught(store_url)
    assert store.forget_word("glorp", "en") == ["ball"]
    assert store.rename_word("أداة", "ar", "جهاز") == ["gizmo"]
    store.close()
    again = KnowledgeStore(store_url)
    assert again.concept_for_word("glorp", "en") is None
    assert again.concept_for_word("جهاز", "ar") == "gizmo"
    assert again.concept_for_word("أداة", "ar") is None
    learned = again.learned_words()
    assert ("glorp", "en", "ball") not in learned and ("جهاز", "ar", "gizmo") in learned
    again.close()


REFUSED = [
    (lambda s, b, c: s.forget_object(9999), "known ids"),
    (lambda s, b, c: s.forget_object("1"), "integer"),
    (lambda s, b, c: s.rename_object(b, "42"), "only a number"),
    (lambda s, b, c: s.rename_object(b, "   "), "empty"),
    (lambda s, b, c: s.rename_object(9999, "toy"), "known ids"),
    (lambda s, b, c: s.forget_word("ball", "en"), "built with"),
    (lambda s, b, c: s.forget_word("zzz", "en"), "no learned word"),
    (lambda s, b, c: s.forget_word("glorp", "fr"), "'en' or 'ar'"),
    (lambda s, b, c: s.rename_word("glorp", "en", "7"), "only a number"),
]


def test_refused_edits_say_why_and_change_nothing():
    store, ball, cup = _taught("sqlite://")
    before = store.export_data()
    for edit, message in REFUSED:
        with pytest.raises(KnowledgeStoreError, match=message):
            edit(store, ball, cup)
        assert store.export_data() == before, message
    store.close()


def test_rename_onto_an_existing_twin_is_refused():
    store = KnowledgeStore("sqlite://")
    a = store.record_object("ball", colour="red", shape="circle")
    store.record_object("toy", colour="red", shape="circle")
    with pytest.raises(KnowledgeStoreError, match="already a toy"):
        store.rename_object(a, "toy")
    assert sorted(o.type for o in store.objects()) == ["ball", "toy"]
    store.close()


def test_rename_word_to_itself_keeps_it():
    store = KnowledgeStore("sqlite://")
    store.add_word("glorp", "en", "ball")
    assert store.rename_word("glorp", "en", "Glorp") == ["ball"]
    assert store.concept_for_word("glorp", "en") == "ball"
    store.close()
