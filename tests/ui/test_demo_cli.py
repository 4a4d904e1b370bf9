"""`marcer demo`'s command line: options and unusable input (the server itself: test_browser)."""

from __future__ import annotations

from pathlib import Path

from marcer.cli import build_parser, main


def test_demo_defaults_bind_localhost() -> None:
    args = build_parser().parse_args(["demo"])
    assert (args.host, args.port, args.speed) == ("127.0.0.1", 8080, 1.0)
    assert args.scene.endswith("blocks.yaml")


def test_demo_with_a_missing_scene_is_unusable(tmp_path: Path) -> None:
    assert main(["demo", "--scene", str(tmp_path / "missing.yaml")]) == 2
