"""Start-up of the command line (issue 11 §1): ``teachbot --help`` <= 0.3 s wall and
``teachbot detect`` on one 640x480 image <= 1.0 s wall.

Each case runs as a fresh process, ``--repeats`` times (default 7); the median wall
time, the median CPU time (user + system, steadier on a shared machine) and the
peak memory (max RSS) of the process are printed. Baselines in the same run:
``python -c pass`` (the interpreter alone) and ``python -c "import cv2, numpy"``
(what any image work costs before it starts); ratios are to both. The images:
a seeded synthetic table scene and, when the data folder has it, a fruit photo of
``fruit-detection-voc`` scaled to 640x480.

Run: ``.venv/bin/python benchmarks/bench_startup.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

TARGETS = {"teachbot --help": 0.3, "teachbot detect (synthetic 640x480)": 1.0,
           "teachbot detect (photo 640x480)": 1.0}


@dataclass(frozen=True)
class Timing:
    """Medians over the runs of one command line."""

    wall_s: float
    cpu_s: float
    max_rss_mib: float


def run_once(argv: list[str], env: dict[str, str]) -> tuple[float, float, float]:
    """Wall seconds, CPU seconds and peak RSS (MiB) of one process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    _pid, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode not in (0, 1):  # detect exits 1 when it finds nothing: still timed
        raise RuntimeError(f"{' '.join(argv)} exited {proc.returncode}")
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0


def measure(argv: list[str], env: dict[str, str], repeats: int) -> Timing:
    run_once(argv, env)  # warm the file cache
    runs = [run_once(argv, env) for _ in range(repeats)]
    return Timing(*(statistics.median(r[i] for r in runs) for i in range(3)))


def make_images(folder: Path) -> dict[str, Path]:
    """The 640x480 images detect is timed on (the photo only when the data is here)."""
    import cv2

    from teachbot.config import load_settings
    from teachbot.vision.synthetic import synthetic_scene

    images = {}
    rgb, _objects = synthetic_scene(n_objects=4, width=640, height=480, seed=3)
    images["synthetic 640x480"] = folder / "synthetic.png"
    cv2.imwrite(str(images["synthetic 640x480"]), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    data = Path(load_settings(None, environ=os.environ).data_dir)
    photos = sorted((data / "fruit-detection-voc").rglob("*.jpg")) if data.is_dir() else []
    if photos:
        bgr = cv2.imread(str(photos[0]))
        images["photo 640x480"] = folder / "photo.png"
        cv2.imwrite(str(images["photo 640x480"]), cv2.resize(bgr, (640, 480)))
    return images


def teachbot_argv() -> list[str]:
    """The installed ``teachbot`` script next to this interpreter, else ``-m``."""
    script = Path(sys.executable).with_name("teachbot")
    if script.is_file():
        return [sys.executable, str(script)]
    return [sys.executable, "-m", "teachbot.interfaces.cli"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=7, help="runs per case (default 7)")
    parser.add_argument("--make-images", metavar="DIR", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.make_images:  # in a child: this process stays small (children's RSS counts it)
        for label, path in make_images(Path(args.make_images)).items():
            print(f"{label}\t{path}")
        return 0
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "osmesa"),
               PYOPENGL_PLATFORM=os.environ.get("PYOPENGL_PLATFORM", "osmesa"),
               TQDM_DISABLE="1")
    tb = teachbot_argv()
    with tempfile.TemporaryDirectory() as tmp:
        cases = {
            "python -c pass": [sys.executable, "-c", "pass"],
            "python -c 'import cv2, numpy'": [sys.executable, "-c", "import cv2, numpy"],
            "teachbot --help": [*tb, "--help"],
        }
        made = subprocess.run([sys.executable, __file__, "--make-images", tmp], env=env,
                              capture_output=True, text=True, check=True, timeout=120)
        for line in made.stdout.splitlines():
            label, path = line.split("\t")
            cases[f"teachbot detect ({label})"] = [*tb, "detect", path]
        load = os.getloadavg()
        print(f"start-up, {args.repeats} runs each, median; {platform.python_version()}, "
              f"{os.cpu_count()} CPUs, load average {load[0]:.1f} at start")
        results = {name: measure(argv, env, args.repeats) for name, argv in cases.items()}
    base = results["python -c pass"].wall_s
    libs = results["python -c 'import cv2, numpy'"].wall_s
    print(f"{'case':40s} {'wall s':>7s} {'cpu s':>6s} {'MiB':>6s} {'/pass':>6s} "
          f"{'/cv2+np':>7s} {'target':>7s}")
    failed = []
    for name, t in results.items():
        target = TARGETS.get(name)
        mark = ""
        if target is not None:
            mark = f"<={target:g} " + ("ok" if t.wall_s <= target else "OVER")
            if t.wall_s > target:
                failed.append(name)
        print(f"{name:40s} {t.wall_s:7.3f} {t.cpu_s:6.3f} {t.max_rss_mib:6.1f} "
              f"{t.wall_s / base:6.1f} {t.wall_s / libs:7.2f} {mark:>7s}")
    print(f"load average {os.getloadavg()[0]:.1f} at end (a shared machine: wall times grow "
          "with it; CPU seconds much less)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
