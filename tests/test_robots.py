"""Robot profiles: loading and its errors, the physics they build, `marcer robot check`,
and that no Panda joint or link is named outside its profile."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from marcer import robots
from marcer.scene.spec import SceneError, load_scene, with_robot
from marcer.sim.world import World
from tests.conftest import SCENES

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ("kuka_iiwa", "panda", "xarm6")


def _marcer(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "marcer.cli", *args], capture_output=True,
                          text=True, timeout=600)


def test_the_three_profiles_ship_and_load() -> None:
    assert set(SHIPPED) <= set(robots.keys())
    for key in SHIPPED:
        m = robots.get(key)
        n = len(m.arm_joints)
        assert len(m.home) == len(m.velocity_limits) == len(m.lower_limits) == n
        assert len(m.acceleration_limits) == n
        assert len(m.gripper_open) == len(m.gripper_closed) == len(m.gripper_joints)
        assert m.gripper_width(m.gripper_positions(0.03)) == pytest.approx(0.03)
    assert len(robots.get("xarm6").arm_joints) == 6


@pytest.mark.parametrize("key", SHIPPED)
def test_each_robot_stands_ready_with_an_open_hand_pointing_down(key: str) -> None:
    spec = with_robot(load_scene(SCENES / "blocks.yaml"), key)
    with World(spec) as world:
        world.step(240)
        model = world.robot.model
        assert world.robot.joint_positions() == pytest.approx(list(model.home), abs=0.02)
        assert world.robot.gripper_width() == pytest.approx(model.gripper_opening_m, abs=0.005)
        # The tool-centre point's z (the approach) points down at the ready pose.
        from scipy.spatial.transform import Rotation

        z = Rotation.from_quat(world.robot.ee_pose().orientation).as_matrix()[:, 2]
        assert z[2] < -0.9


def _profile(tmp_path: Path, **change: Any) -> Path:
    import yaml

    raw = yaml.safe_load((robots.robots_dir() / "panda.yaml").read_text())
    for dotted, value in change.items():
        node = raw
        *parents, last = dotted.split("__")
        for k in parents:
            node = node[k]
        node[last] = value
    raw["urdf"] = "franka_panda/panda.urdf"
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


@pytest.mark.parametrize(("change", "words"), [
    ({"arm__joints": ["panda_joint1", "elbow"]}, r"arm\.joints: no movable joint 'elbow'"),
    ({"tcp__link": "wrist"}, r"tcp\.link: no link 'wrist'"),
    ({"ready": [0.0, 1.0]}, r"ready: 2 values for 7 arm joints"),
    ({"gripper__open": [0.04]}, r"gripper\.open: 1 values for 2 gripper joints"),
    ({"urdf_file": "x"}, r"urdf_file: Extra inputs"),
    ({"tcp__closing_axis": [0, 0, 1]}, r"tcp: approach_axis and closing_axis"),
])
def test_a_bad_profile_names_its_file_and_field(tmp_path: Path, change: dict[str, Any],
                                                words: str) -> None:
    path = _profile(tmp_path, **change)
    with pytest.raises(robots.RobotProfileError, match=words) as info:
        robots.load_profile(path)
    assert str(path) in str(info.value)


def test_a_scene_names_a_profile_by_key_or_by_a_path_beside_it(tmp_path: Path) -> None:
    (tmp_path / "arms").mkdir()
    _profile(tmp_path / "arms", name="mine").rename(tmp_path / "arms" / "mine.yaml")
    scene = (SCENES / "blocks.yaml").read_text()
    (tmp_path / "s.yaml").write_text(re.sub(r"(?m)^robot:.*\n", "", scene)
                                     + "robot: arms/mine.yaml\n")
    spec = load_scene(tmp_path / "s.yaml")
    assert robots.get(spec.robot).key == "mine"
    (tmp_path / "t.yaml").write_text(scene + "robot: baxter\n")
    with pytest.raises(SceneError, match="robot: unknown robot 'baxter'; known: .*xarm6"):
        load_scene(tmp_path / "t.yaml")


def test_robot_check_reports_and_exits_by_its_verdict() -> None:
    good = _marcer("robot", "check", "panda", "--json")
    assert good.returncode == 0, good.stderr
    report = json.loads(good.stdout)
    assert report["ok"] is True and report["grid_reached"] == report["grid_points"] > 20
    assert report["ready_self_contacts"] == [] and report["arm_joints"][0] == "panda_joint1"
    text = _marcer("robot", "check", "xarm6")
    assert text.returncode == 0 and "top-down IK reaches" in text.stdout
    unknown = _marcer("robot", "check", "baxter", "--json")
    assert unknown.returncode == 2 and "unknown robot 'baxter'" in unknown.stderr


def test_suggest_ignore_finds_the_pairs_a_profile_left_out(tmp_path: Path) -> None:
    import yaml

    from marcer.manipulation import robot_check

    raw = yaml.safe_load((robots.robots_dir() / "xarm6.yaml").read_text())
    raw["urdf"], raw["ignore_collisions"] = "xarm/xarm6_with_gripper.urdf", []
    path = tmp_path / "bare_xarm.yaml"
    path.write_text(yaml.safe_dump(raw))
    report = robot_check.check(str(path), suggest=50)
    assert not report.ok and report.ready_self_contacts
    assert ["left_outer_knuckle", "left_inner_knuckle"] in report.suggest_ignore
    # The base and the first link cannot reach the hand: never in contact.
    assert ["link_base", "link1"] not in report.never_in_contact  # neighbours: not checked
    assert any("link_base" in pair for pair in report.never_in_contact)
    assert not set(map(tuple, report.never_in_contact)) & set(map(tuple,
                                                                   report.suggest_ignore))


PANDA_NAME = re.compile(r"panda_(joint|link|finger|hand|grasptarget|leftfinger|rightfinger)")


def test_no_panda_joint_or_link_is_named_outside_its_profile() -> None:
    found = []
    for path in sorted((ROOT / "src").rglob("*")):
        if path.is_file() and path.suffix in (".py", ".yaml", ".urdf", ".launch", ".xml"):
            for n, line in enumerate(path.read_text().splitlines(), 1):
                if PANDA_NAME.search(line):
                    found.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not found, "\n".join(found)


def test_robot_option_swaps_the_scenes_robot_and_refuses_an_unknown_one() -> None:
    from tests.conftest import SCENARIOS

    scenario = str(SCENARIOS / "00_move_and_settle.yaml")
    ok = _marcer("scenario", "run", scenario, "--robot", "kuka_iiwa", "--json")
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["passed"] is True
    bad = _marcer("scenario", "run", scenario, "--robot", "baxter")
    assert bad.returncode == 2 and "unknown robot 'baxter'" in bad.stderr


def test_bench_scenes_stay_within_the_robots_reach() -> None:
    import random

    from marcer.bench.manipulation import random_block_scene
    from marcer.scene.layout import Layout

    for i in range(10):
        spec = random_block_scene(random.Random(i), i, "xarm6")
        assert spec.robot == "xarm6"
        for name, placement in Layout(spec).placements.items():
            x, y = placement.position[:2]
            assert (x * x + y * y) ** 0.5 < robots.get("xarm6").reach_m, name
