"""The appearance memory file beside the knowledge database."""

from __future__ import annotations

import os

import numpy as np
import pytest

from teachbot.knowledge.appearance import appearance_path, load_appearance, save_appearance
from teachbot.learning.datasets import load_labelled_dir
from teachbot.learning.ensemble import HybridEnsemble, seed_learners


@pytest.fixture(scope="module")
def views(data_dir):
    return load_labelled_dir(
        data_dir / "coil-100", labels=["obj4", "obj13", "obj28"], pose_step_deg=30
    )


def _ensemble(views):
    ens = HybridEnsemble(seed_learners(colour_texture=2, tiny_pic=1, keypoint=1))
    ens.fit([v.roi for v in views[::2]], [v.label for v in views[::2]])
    return ens


def test_path_beside_the_database():
    assert appearance_path("var/kb.db") == appearance_path("sqlite:///var/kb.db")
    assert str(appearance_path("var/kb.db")).endswith("var/kb.db.appearance.npz")
    for url in ("sqlite://", "postgresql+psycopg://u:p@host/kb"):
        with pytest.raises(ValueError, match="not a SQLite file"):
            appearance_path(url)


def test_save_and_load_give_the_same_memory_and_answers(views, tmp_path):
    ens = _ensemble(views)
    path = save_appearance(ens, appearance_path(tmp_path / "sub" / "kb.db"))
    assert path.is_file() and not list(path.parent.glob("*.tmp"))
    again = load_appearance(path)
    rois = [v.roi for v in views[1::2]]
    a, b = ens.predict(rois), again.predict(rois)
    assert (a[0] == b[0]).all() and np.allclose(a[1], b[1])
    assert again.classes_.tolist() == ["obj13", "obj28", "obj4"]
    # teaching continues after loading
    again.add_object(rois[:3], "obj4")
    assert again.labels.size == ens.labels.size + 3


def test_a_failed_write_keeps_the_previous_file(views, tmp_path, monkeypatch):
    ens = _ensemble(views)
    path = save_appearance(ens, tmp_path / "kb.db.appearance.npz")
    before = path.read_bytes()
    ens.add_object([views[1].roi], "obj13")

    def disk_full(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", disk_full)
    with pytest.raises(OSError, match="space"):
        save_appearance(ens, path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]


def test_wrong_or_damaged_files_are_refused(views, tmp_path):
    with pytest.raises(FileNotFoundError):
        load_appearance(tmp_path / "none.npz")
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip file")
    with pytest.raises(ValueError, match="not a readable"):
        load_appearance(junk)
    other = tmp_path / "other.npz"
    np.savez(other, x=np.zeros(3))
    with pytest.raises(ValueError, match="__meta__"):
        load_appearance(other)
    ens = _ensemble(views)
    path = save_appearance(ens, tmp_path / "kb.npz")
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    meta = bytes(arrays["__meta__"]).decode().replace('"file_version": 1', '"file_version": 7')
    arrays["__meta__"] = np.frombuffer(meta.encode(), np.uint8)
    np.savez(path, **arrays)
    with pytest.raises(ValueError, match="version 7"):
        load_appearance(path)


def test_appearance_memory_learns_saves_and_reopens(views, tmp_path):
    from teachbot.knowledge.appearance import AppearanceMemory

    path = appearance_path(tmp_path / "kb.db")
    memory = AppearanceMemory(path)
    assert memory.recognise(views[0].roi) is None and not path.exists()
    memory.learn(views[0].roi, views[0].label)  # one view: nothing to tell it from
    assert memory.recognise(views[5].roi) == (views[0].label, 1.0)
    for label in ("obj4", "obj13", "obj28"):
        memory.learn([v.roi for v in views[::2] if v.label == label], label)
    again = AppearanceMemory(path)
    assert again.labels == ["obj13", "obj28", "obj4"]
    test = list(views[1::2])
    hits = sum(again.recognise(v.roi)[0] == v.label for v in test)
    assert hits >= 0.8 * len(test)


def test_the_calibrated_unknown_is_saved_and_one_label_is_a_memory(views, tmp_path):
    from teachbot.knowledge.appearance import AppearanceMemory
    from teachbot.learning.novelty import NoveltyParams

    params = NoveltyParams(combine="max", weights=(("colour_texture", 1.0),),
                           margins=(("colour_texture", 2.0),))

    def factory():
        return HybridEnsemble(seed_learners(colour_texture=2, tiny_pic=1, keypoint=0),
                              novelty=params)

    path = appearance_path(tmp_path / "kb.db")
    memory = AppearanceMemory(path, ensemble_factory=factory)
    memory.learn([v.roi for v in views[::2] if v.label == "obj4"], "obj4")
    own = [v.roi for v in views[1::2] if v.label == "obj4"]
    other = [v.roi for v in views[1::2] if v.label != "obj4"]
    assert memory.recognise(own)[0] == "obj4"
    assert sum(memory.recognise(r)[0] == "unknown" for r in other) >= 0.8 * len(other)
    again = AppearanceMemory(path)  # the file says it has a novelty model
    assert again.ensemble.novelty_params == params
    assert [again.recognise(r) for r in other] == [memory.recognise(r) for r in other]


def _factory():
    return HybridEnsemble(seed_learners(colour_texture=2, tiny_pic=1, keypoint=1))


def test_forgetting_one_look_unlearns_its_views_only_and_survives_a_reload(views, tmp_path):
    from teachbot.knowledge.appearance import AppearanceMemory, look_key

    path = tmp_path / "kb.db.appearance.npz"
    memory = AppearanceMemory(path, ensemble_factory=_factory)
    by_label = {lab: [v.roi for v in views if v.label == lab] for lab in ("obj4", "obj13")}
    memory.learn(by_label["obj4"][:4], "cup", look=look_key("red", "circle"))
    memory.learn(by_label["obj13"][:4], "cup", look=look_key("blue", "square"))
    assert memory.views_of("cup").sum() == 8
    assert memory.forget("cup", look_key("red", "circle")) == 4
    again = AppearanceMemory(path, ensemble_factory=_factory)
    assert again.looks == [look_key("blue", "square")] * 4
    assert again.views_of("cup", look_key("red", "circle")).sum() == 0
    assert again.forget("cup", look_key("red", "circle")) == 0  # nothing of that look is left
    assert again.forget("cup") == 4 and again.labels == []
    assert AppearanceMemory(path, ensemble_factory=_factory).recognise(by_label["obj4"][0]) is None


def test_relabelling_one_look_moves_its_views_to_the_new_name(views, tmp_path):
    from teachbot.knowledge.appearance import AppearanceMemory, look_key

    path = tmp_path / "kb.db.appearance.npz"
    memory = AppearanceMemory(path, ensemble_factory=_factory)
    rois = {lab: [v.roi for v in views if v.label == lab] for lab in ("obj4", "obj13")}
    memory.learn(rois["obj4"][:4], "cup", look=look_key("red", None))
    memory.learn(rois["obj13"][:4], "box", look=look_key("blue", None))
    assert memory.relabel("cup", "mug", look_key("red", None)) == 4
    again = AppearanceMemory(path, ensemble_factory=_factory)
    assert again.labels == ["box", "mug"]
    assert again.recognise(rois["obj4"][5])[0] == "mug"


def test_a_file_from_before_looks_matches_any_look(views, tmp_path):
    from teachbot.knowledge.appearance import ANY_LOOK, AppearanceMemory, look_key

    path = save_appearance(_ensemble(views), tmp_path / "kb.db.appearance.npz")  # no looks
    memory = AppearanceMemory(path, ensemble_factory=_factory)
    assert set(memory.looks) == {ANY_LOOK}
    n = int(memory.views_of("obj4").sum())
    assert memory.forget("obj4", look_key("green", "circle")) == n
