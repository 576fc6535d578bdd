"""``teachbot shapes train`` and ``teachbot evaluate shapes`` end to end (small runs)."""

from __future__ import annotations

import json

import cv2
import numpy as np

from teachbot.interfaces.cli import main
from teachbot.vision.shape import load_models

TRIANGLE = np.array([[15, 85], [85, 85], [50, 20]])


def write_labelled_dir(folder):
    folder.mkdir()
    rows = ["file,label"]
    pictures = {
        "c.png": ("circle", lambda im: cv2.circle(im, (50, 50), 30, 0, -1)),
        "s.png": ("square", lambda im: cv2.rectangle(im, (25, 25), (75, 75), 0, -1)),
        "t.png": ("triangle", lambda im: cv2.fillPoly(im, [TRIANGLE], 0)),
        "x.png": ("blob", lambda im: cv2.fillPoly(
            im, [np.array([[20, 20], [80, 20], [50, 45], [80, 80], [20, 80], [45, 50]])], 0)),
    }
    for name, (label, draw) in pictures.items():
        image = np.full((100, 100), 255, np.uint8)
        draw(image)
        if name == "s.png":
            image = 255 - image  # light on dark must work too
        cv2.imwrite(str(folder / name), image)
        rows.append(f"{name},{label}")
    (folder / "labels.csv").write_text("\n".join(rows) + "\n")


def test_evaluate_shapes_json_on_a_small_directory(tmp_path, capsys):
    folder = tmp_path / "pics"
    write_labelled_dir(folder)
    code = main([
        "evaluate", "shapes", "--data", str(folder), "--part", "all", "--synthetic", "0",
        "--classifiers", "contour", "zernike_contour", "--json", "--quiet",
    ])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    (results,) = report["sets"].values()
    default = results["zernike_contour"]
    assert default["counts"] == {"circle": 1, "square": 1, "triangle": 1, "unknown": 1}
    assert default["accuracy"] >= 75.0
    assert set(results["contour"]["confusion"]) == {"circle", "square", "triangle", "unknown"}


def test_evaluate_shapes_rejects_missing_labels(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert main(["evaluate", "shapes", "--data", str(tmp_path / "empty"), "--quiet"]) == 2
    assert "labels.csv" in capsys.readouterr().err


def test_shapes_train_writes_a_loadable_model(tmp_path, capsys):
    out = tmp_path / "model.npz"
    code = main([
        "shapes", "train", "--synthetic", "6", "--only", "raw_nn", "neuro_zernike",
        "--out", str(out), "--quiet",
    ])
    assert code == 0
    assert "trained 2 classifiers" in capsys.readouterr().out
    models = load_models(out)
    assert {"raw_nn", "neuro_zernike", "contour"} <= set(models)
    mask = np.zeros((60, 60), bool)
    mask[15:45, 15:45] = True
    label, confidence = models["neuro_zernike"].predict([mask])[0]
    assert isinstance(label, str) and 0.0 <= confidence <= 1.0


def test_shapes_train_only_refuses_to_overwrite_the_shipped_model(capsys):
    from teachbot.vision.shape import DEFAULT_MODEL_PATH

    before = DEFAULT_MODEL_PATH.read_bytes()
    code = main(["shapes", "train", "--synthetic", "2", "--only", "raw_nn", "--quiet"])
    assert code == 2
    err = capsys.readouterr().err
    assert "--merge" in err and "zernike_contour" in err
    assert DEFAULT_MODEL_PATH.read_bytes() == before


def test_shapes_train_merge_keeps_the_other_classifiers(tmp_path, capsys):
    from teachbot.vision.shape import model_names

    out = tmp_path / "model.npz"
    assert main(["shapes", "train", "--synthetic", "4", "--only", "raw_nn", "neuro_contour",
                 "--out", str(out), "--quiet"]) == 0
    before = load_models(out)["neuro_contour"].params["w0"].copy()
    assert main(["shapes", "train", "--synthetic", "4", "--seed", "3", "--only", "raw_nn",
                 "--out", str(out), "--merge", "--quiet"]) == 0
    assert "merged into" in capsys.readouterr().out
    assert sorted(model_names(out)) == ["neuro_contour", "raw_nn"]
    np.testing.assert_array_equal(load_models(out)["neuro_contour"].params["w0"], before)


def test_shapes_train_rule_only_is_a_clear_error(tmp_path, capsys):
    code = main(["shapes", "train", "--only", "contour", "--out", str(tmp_path / "m.npz")])
    assert code == 2
    assert "nothing to train" in capsys.readouterr().err
