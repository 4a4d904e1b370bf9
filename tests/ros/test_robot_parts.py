"""The robot interface's pieces without a master: trajectory timing and the mocap table."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("rospy")

from marcer import robots  # noqa: E402
from marcer.ros.mocap import mocap_topics  # noqa: E402
from marcer.ros.parts.robot_driver import retime  # noqa: E402
from marcer.scene.spec import SceneError, load_scene, parse_scene  # noqa: E402
from tests.ros.conftest import SCENE  # noqa: E402

PANDA = robots.get("panda")
"""The ROS tests run the Panda (its names and limits come from its profile)."""

# A free move, a straight line, a corner and a long sweep of the base joint.
PATHS = {
    "sweep": [[0.0, -0.6, 0.0, -2.4, 0.0, 1.8, 0.785], [2.5, -0.6, 0.0, -2.4, 0.0, 1.8, 0.785]],
    "line": [list(np.linspace([0, -0.6, 0, -2.4, 0, 1.8, 0.785], [0.3, 0.2, 0.1, -1.6, 0.2, 2.2,
                                                                   1.0], 20)[i])
             for i in range(20)],
    "corner": [[0, -0.6, 0, -2.4, 0, 1.8, 0.785], [0.5, -0.6, 0, -2.4, 0, 1.8, 0.785],
               [0.5, 0.0, 0, -2.4, 0, 1.8, 0.785]],
}


@pytest.mark.parametrize("name", sorted(PATHS))
@pytest.mark.parametrize("scale", [0.3, 0.1, 1.0])
def test_retimed_trajectories_keep_within_the_limits_times_the_scale(name: str,
                                                                     scale: float) -> None:
    path = np.asarray(PATHS[name], dtype=float)
    t = np.asarray(retime(path.tolist(), PANDA, scale))
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    v = np.diff(path, axis=0) / np.diff(t)[:, None]
    vmax = np.asarray(PANDA.velocity_limits) * scale
    assert np.all(np.abs(v) <= vmax * 1.001), (np.abs(v) / vmax).max()
    # Slower scales take longer; at 0.3 the sweep of 2.5 rad takes more than 2.5/(0.3 * 2.175).
    if name == "sweep":
        assert t[-1] > 2.5 / (scale * PANDA.velocity_limits[0])


def test_ramps_respect_the_acceleration_limits() -> None:
    path = np.asarray(PATHS["sweep"])
    dense = np.linspace(path[0], path[1], 200)
    t = np.asarray(retime(dense.tolist(), PANDA, 0.3))
    v = np.diff(dense, axis=0) / np.diff(t)[:, None]
    mid = (t[1:] + t[:-1]) / 2
    a = np.diff(v, axis=0) / np.diff(mid)[:, None]
    amax = np.asarray(PANDA.acceleration_limits) * 0.3
    assert np.all(np.abs(a) <= amax * 1.05), (np.abs(a) / amax).max()


def test_mocap_topics_follow_vicon_bridge_unless_the_scene_says_otherwise() -> None:
    spec = load_scene(SCENE)
    topics = mocap_topics(spec)
    assert topics["red block"] == "/vicon/red_block/red_block"
    raw = spec.model_dump(mode="json")
    raw["mocap"] = {"red block": "/vicon/cube_2/cube_2"}
    assert mocap_topics(parse_scene(raw))["red block"] == "/vicon/cube_2/cube_2"


@pytest.mark.parametrize("table, words", [
    ({"purple block": "/vicon/p/p"}, "does not have"),
    ({"red block": "vicon/red"}, "must start with /"),
])
def test_a_bad_mocap_table_names_the_problem(table: dict[str, str], words: str) -> None:
    raw = load_scene(SCENE).model_dump(mode="json")
    raw["mocap"] = table
    with pytest.raises((SceneError, ValueError), match=words):
        parse_scene(raw)
