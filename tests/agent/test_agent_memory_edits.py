"""Forgetting and renaming through the Controller: the memory changes and the
conversation follows at once (the lexicon and the looks are updated)."""

from __future__ import annotations

import pytest

from teachbot.agent.controller import Controller
from teachbot.knowledge.store import KnowledgeStore, KnowledgeStoreError


def _taught(c: Controller) -> int:
    c.respond("the red one is a glorp")
    c.respond("yes")
    assert "glorp" in c.respond("point at the glorp").reply
    return next(o["id"] for o in c.memory()["objects"] if o["type"] == "glorp")


def test_a_forgotten_word_is_no_longer_understood(tmp_path):
    url = f"sqlite:///{tmp_path}/m.db"
    with Controller.open(url, scene="demo") as c:
        _taught(c)
        assert c.forget_word("glorp", "en") == ["glorp"]
        assert c.respond("point at the glorp").unknown_words == ["glorp"]
    with KnowledgeStore(url) as store:
        assert store.concept_for_word("glorp", "en") is None


def test_a_renamed_object_answers_to_its_new_name_only(tmp_path):
    url = f"sqlite:///{tmp_path}/m.db"
    with Controller.open(url, scene="demo") as c:
        oid = _taught(c)
        info = c.rename_object(oid, "blorb")
        assert (info.id, info.type) == (oid, "blorb")
        turn = c.respond("point at the blorb")
        assert turn.unknown_words == [] and "blorb" in turn.reply
        assert turn.action and turn.action["ok"]
        with pytest.raises(KnowledgeStoreError, match="known ids"):
            c.forget_object(oid + 100)
        c.forget_object(oid)
        assert c.memory()["objects"] == []
    with KnowledgeStore(url) as store:
        assert store.objects() == []
