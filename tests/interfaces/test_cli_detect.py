import json
import subprocess
import sys

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.interfaces.cli import main
from teachbot.vision.synthetic import synthetic_scene


@pytest.fixture()
def scene_file(tmp_path):
    img, objects = synthetic_scene(seed=5, n_objects=3, width=320, height=240)
    path = tmp_path / "scene.png"
    cv2.imwrite(str(path), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    return path, objects


def test_help_lists_commands(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    for command in ("detect", "evaluate", "demo"):
        assert command in out


def test_detect_json_lines(scene_file, capsys):
    path, objects = scene_file
    assert main(["detect", str(path), "--json"]) == 0
    records = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert sorted(r["colour"] for r in records) == sorted(o.colour for o in objects)
    for r in records:
        assert set(r) >= {"file", "bbox", "centroid", "area", "colour", "colour_confidence",
                          "shape", "shape_confidence"}
        assert len(r["bbox"]) == 4


def test_detect_table_annotated_output_and_colour_filter(scene_file, tmp_path, capsys):
    path, objects = scene_file
    out_dir = tmp_path / "out"
    colour = objects[0].colour
    assert main(["detect", str(path), "--colour", colour, "--out", str(out_dir)]) == 0
    text = capsys.readouterr().out
    assert colour in text and "colour" in text.splitlines()[0]
    written = cv2.imread(str(out_dir / "scene_png_detect.png"))
    assert written is not None and written.shape[:2] == (240, 320)


def test_detect_folder_and_video(scene_file, tmp_path, capsys):
    path, _ = scene_file
    video = tmp_path / "clip.avi"
    frame = cv2.imread(str(path))
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 5,
                             (frame.shape[1], frame.shape[0]))
    for _ in range(3):
        writer.write(frame)
    writer.release()
    assert main(["detect", str(path.parent), str(video), "--json", "--no-shapes"]) == 0
    files = {json.loads(line)["file"] for line in capsys.readouterr().out.splitlines()}
    assert str(path) in files
    assert {f"{video}#0", f"{video}#2"} <= files


def test_detect_bad_inputs_are_reported_and_the_rest_goes_on(scene_file, tmp_path, capsys):
    path, _ = scene_file
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"\x89PNG not really")
    assert main(["detect", str(bad), str(path), "--json", "--no-shapes"]) == 1
    captured = capsys.readouterr()
    assert "broken.png" in captured.err and "decode" in captured.err
    assert captured.out.strip()  # the good image was still processed


def test_console_script_runs():
    result = subprocess.run([sys.executable, "-m", "teachbot.interfaces.cli", "--version"],
                            capture_output=True, text=True, check=True)
    assert "teachbot" in result.stdout


def test_evaluate_detection_small(data_dir, capsys):
    assert main(["evaluate", "detection", "--data", str(data_dir), "--limit", "6", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["fruit"]["images"] == 6
    assert 0.0 <= report["fruit"]["recall"] <= 1.0
    assert report["coil"]["not-black"]["mean_q"] > 0.8


def test_evaluate_lighting_and_edges_small(data_dir, capsys):
    assert main(["evaluate", "lighting", "--data", str(data_dir), "--limit", "4", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    synth = report["synthetic shapes"]
    assert synth["hsv_table"][3] == 1.0  # at 1.0x every drawn colour is named right
    assert synth["mean_rgb"][0] < synth["hsv_table"][0]  # dim light: RGB fails first
    assert main(["evaluate", "edges", "--data", str(data_dir), "--images", "5", "--json"]) == 0
    edges = json.loads(capsys.readouterr().out)["operators"]
    assert edges["canny 40/100"]["outline_recall"] > 0.5


def test_outputs_of_same_named_inputs_do_not_overwrite_each_other(tmp_path, capsys):
    """x/pic.png, y/pic.png and y/pic.jpg give three annotated images; '#' in a folder name too."""
    from teachbot.vision.synthetic import synthetic_scene

    frame, _ = synthetic_scene(seed=1, n_objects=2)
    bgr = cv2.cvtColor(frame, cv2.COLOR_RGB2BGR)
    src = tmp_path / "in #1"
    for rel in ("x/pic.png", "y/pic.png", "y/pic.jpg"):
        (src / rel).parent.mkdir(parents=True, exist_ok=True)
        cv2.imwrite(str(src / rel), bgr)
    out = tmp_path / "out"
    assert main(["detect", str(src), "--out", str(out), "--json"]) == 0
    written = sorted(p.relative_to(out).as_posix() for p in out.rglob("*.png"))
    assert written == ["x/pic_png_detect.png", "y/pic_jpg_detect.png", "y/pic_png_detect.png"]
    assert "3 annotated image(s)" in capsys.readouterr().err


def test_an_out_folder_that_cannot_be_written_is_refused_before_any_work(tmp_path, capsys):
    image = tmp_path / "a.png"
    cv2.imwrite(str(image), np.zeros((64, 64, 3), np.uint8))
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    assert main(["detect", str(image), "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert "cannot create this folder" in err and "Traceback" not in err
    assert main(["detect", str(image), "--out", str(blocker)]) == 2
    assert "not a folder" in capsys.readouterr().err


def test_a_24_megapixel_photo_is_detected_with_boxes_in_its_own_pixels(tmp_path, capsys):
    """A normal camera photo (6000 x 4000) is shrunk for detection, not refused."""
    small = np.zeros((400, 600, 3), np.uint8)
    cv2.rectangle(small, (100, 120), (220, 260), (0, 0, 255), -1)  # red (BGR), x 100-220
    photo = tmp_path / "photo.jpg"
    cv2.imwrite(str(photo), cv2.resize(small, (6000, 4000), interpolation=cv2.INTER_NEAREST))
    assert main(["detect", str(photo), "--json", "--no-shapes"]) == 0
    records = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    red = [r for r in records if r["colour"] == "red"]
    assert len(red) == 1
    x, y, w, h = red[0]["bbox"]
    assert abs(x - 1000) <= 10 and abs(y - 1200) <= 10  # the photo's pixels, not the shrunk ones
    assert abs(w - 1210) <= 20 and abs(h - 1410) <= 20


@settings(max_examples=40, deadline=None)
@given(data=st.binary(max_size=2000), suffix=st.sampled_from([".png", ".jpg", ".mp4", ".txt"]))
def test_any_file_gives_a_stated_exit_and_a_message_never_a_traceback(tmp_path_factory, data,
                                                                       suffix):
    import contextlib
    import io

    folder = tmp_path_factory.mktemp("fuzz")
    path = folder / f"input{suffix}"
    path.write_bytes(data)
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(["detect", str(path), "--json", "--no-shapes"])
    assert code in (0, 1, 2)
    assert "Traceback" not in err.getvalue()
    if code != 0:
        assert "teachbot detect:" in err.getvalue()
