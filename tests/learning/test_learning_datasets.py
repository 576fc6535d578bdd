"""Labelled view sets and the angle-block split."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from teachbot.learning.datasets import (
    SUBSETS,
    angle_block_split,
    load_labelled_dir,
    mask_dark_background,
    roi_from_image,
)


def test_angle_block_split_of_24_poses():
    poses = np.arange(24) * 15.0
    labels = ["a"] * 24 + ["b"] * 24
    train, test = angle_block_split(labels, np.concatenate([poses, poses[::-1]]))
    assert train.size == 30 and test.size == 18
    train_a = sorted(poses[train[train < 24]].tolist())
    test_a = sorted(poses[test[test < 24]].tolist())
    assert train_a == [0, 15, 30, 45, 60, 120, 135, 150, 165, 180, 240, 255, 270, 285, 300]
    assert test_a == [75, 90, 105, 195, 210, 225, 315, 330, 345]
    # poses given in reverse order give the same angles
    b_poses = np.concatenate([poses, poses[::-1]])
    assert sorted(b_poses[train[train >= 24]].tolist()) == train_a
    assert not set(train.tolist()) & set(test.tolist())


def test_angle_block_split_rejects_too_few_views():
    with pytest.raises(ValueError, match="needs more than 15"):
        angle_block_split(["a"] * 15, np.arange(15) * 24.0)
    with pytest.raises(ValueError, match="multiple"):
        angle_block_split(["a"] * 24, np.arange(24) * 15.0, n_train=14)
    with pytest.raises(ValueError, match="labels"):
        angle_block_split(["a"] * 3, [0.0, 1.0])


def test_mask_dark_background_keeps_the_largest_bright_blob():
    img = np.full((64, 64, 3), 25, np.uint8)
    cv2.circle(img, (30, 30), 15, (200, 50, 50), -1)
    img[2:4, 60:62] = 255  # a speck
    mask = mask_dark_background(img)
    assert mask[30, 30] and not mask[2, 60] and not mask[0, 0]
    roi = roi_from_image(img)
    assert roi.image.shape[:2] == roi.mask.shape == (31, 31)
    with pytest.raises(ValueError, match="no object"):
        roi_from_image(np.full((32, 32, 3), 25, np.uint8))


def test_load_a_labels_csv_directory(tmp_path):
    (tmp_path / "img").mkdir()
    rows = ["file,label,pose_deg"]
    for i, pose in enumerate((0, 5, 10, 15)):
        img = np.full((40, 40, 3), 10, np.uint8)
        cv2.rectangle(img, (10, 10), (20 + i, 30), (0, 200, 0), -1)
        cv2.imwrite(str(tmp_path / "img" / f"v{i}.png"), img)
        rows.append(f"img/v{i}.png,{'box' if i < 2 else 'bar'},{pose}")
    (tmp_path / "labels.csv").write_text("\n".join(rows) + "\n")
    views = load_labelled_dir(tmp_path)
    assert [v.label for v in views] == ["box", "box", "bar", "bar"]
    assert views[3].roi.image.shape == (21, 14, 3)
    assert [v.pose_deg for v in load_labelled_dir(tmp_path, pose_step_deg=10)] == [0, 10]
    assert len(load_labelled_dir(tmp_path, labels=["bar"])) == 2
    with pytest.raises(ValueError, match="not in"):
        load_labelled_dir(tmp_path, labels=["cup"])


def test_bad_labels_csv(tmp_path):
    with pytest.raises(ValueError, match=r"labels\.csv"):
        load_labelled_dir(tmp_path)
    (tmp_path / "labels.csv").write_text("file,name\nx.png,a\n")
    with pytest.raises(ValueError, match="columns"):
        load_labelled_dir(tmp_path)
    (tmp_path / "labels.csv").write_text("file,label,pose_deg\nx.png,a,left\n")
    with pytest.raises(ValueError, match="not a number"):
        load_labelled_dir(tmp_path)


def test_real_coil_subsets_load(data_dir):
    views = load_labelled_dir(data_dir / "coil-100", labels=SUBSETS["similar3"])
    assert len(views) == 72 and {v.label for v in views} == set(SUBSETS["similar3"])
    # the mask covers the object, not the black velvet
    fractions = [v.roi.mask.mean() for v in views]
    assert min(fractions) > 0.3
    grey = load_labelled_dir(data_dir / "coil-20-proc", labels=["obj1"], pose_step_deg=15)
    assert len(grey) == 24 and grey[0].roi.image.shape[2] == 3
