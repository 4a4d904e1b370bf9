"""The command line: scene check / show, run, bench."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

from tests.conftest import SCENES


def _marcer(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "marcer.cli", *args], capture_output=True,
                          text=True, timeout=600)


def test_scene_check_examples_and_a_bad_file(write_yaml: Any) -> None:
    ok = _marcer("scene", "check", *map(str, sorted(SCENES.glob("*.yaml"))))
    assert ok.returncode == 0, ok.stderr
    assert ok.stdout.count("ok ") == len(list(SCENES.glob("*.yaml")))
    bad = write_yaml("bad.yaml", {"surfaces": [{"name": "t", "kind": "table", "center": [0.5, 0],
                                                "size": [0.5, 0.5]}],
                                  "objects": [{"name": "x", "kind": "block", "color": "mauve",
                                               "size": 0.05, "on": "t", "at": [0.5, 0]}]})
    out = _marcer("scene", "check", str(bad), "--json")
    assert out.returncode == 1
    row = json.loads(out.stdout)
    assert row["ok"] is False and row["field"] == "color" and "mauve" in row["error"]


def test_scene_show_writes_a_picture_of_the_world(tmp_path: Path) -> None:
    png = tmp_path / "kitchen.png"
    out = _marcer("scene", "show", str(SCENES / "kitchen.yaml"), "--png", str(png), "--width",
                  "320", "--height", "240")
    assert out.returncode == 0, out.stderr
    img = np.asarray(Image.open(png))
    assert img.shape == (240, 320, 3)
    # The red cheezit is in the picture: strongly red pixels exist.
    red = (img[..., 0] > 150) & (img[..., 1] < 60) & (img[..., 2] < 60)
    assert red.sum() > 50


def test_run_says_commands_headless() -> None:
    out = _marcer("run", "--scene", str(SCENES / "blocks.yaml"), "stack the yellow block on the "
                  "blue block", "what are you holding", "--json")
    assert out.returncode == 0, out.stderr
    steps = json.loads(out.stdout)["steps"]
    assert steps[0]["intent"]["literals"] == [["on", "yellow block", "blue block"]]
    assert steps[1]["reply"] == "I am not holding anything."


def test_bench_sim_json_shape() -> None:
    out = _marcer("bench", "sim", "--quick", "--json")
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["machine"]["cpus"] >= 1 and "started" in report
    metrics = report["suites"]["sim"]["metrics"]
    # Per-scene rows name their object count; the process rows (peak_rss_mb, ...) do not.
    names = {(m["name"], m["params"].get("objects")) for m in metrics}
    assert {("realtime_factor", 4), ("scene_build_seconds", 16)} <= names
    assert all(m["value"] > 0 for m in metrics)


def test_bench_unknown_suite_is_unusable() -> None:
    out = _marcer("bench", "nosuch")
    assert out.returncode == 2 and "unknown suite 'nosuch'" in out.stderr
