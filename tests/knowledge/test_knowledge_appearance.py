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
