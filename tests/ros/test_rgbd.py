"""The camera over ROS: the sim streams RGB-D frames, the perception node runs the pipeline."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from marcer.ros import names
from marcer.ros.parts import camera
from tests.ros.conftest import RosGraph

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def rgbd(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RosGraph]:
    """Every part in one node, perceiving through the camera topics."""
    graph = RosGraph(tmp_path_factory.mktemp("ros_rgbd"))
    try:
        graph.start_master()
        graph.node("all", "--perception", "rgbd")
        graph.wait(lambda: graph.try_call(names.SIM_TRUTH)["ok"], 90, "the all-in-one node")
        yield graph
    finally:
        graph.close()


@pytest.mark.parametrize("topic, msg_type", [
    (camera.COLOR, "sensor_msgs/Image"), (camera.DEPTH, "sensor_msgs/Image"),
    (camera.INFO, "sensor_msgs/CameraInfo")])
def test_the_sim_streams_standard_camera_messages(rgbd: RosGraph, topic: str,
                                                  msg_type: str) -> None:
    rgbd.seen(topic)
    count, got = rgbd.wait(lambda: (c := rgbd.seen(topic))[0] > 0 and c, 20,
                           f"a message on {topic}")
    assert got == msg_type


def test_detections_from_the_camera_topics_match_the_physics(rgbd: RosGraph) -> None:
    """Every block found, in its colour, within 1 cm of its true position."""
    frame = rgbd.call(names.DETECT)
    truth = rgbd.truth()["objects"]
    by_color = {d["color"]: d for d in frame["detections"]}
    for name, obj in truth.items():
        color = name.split()[0]
        assert color in by_color, f"{name} not detected: {frame['detections']}"
        got = by_color[color]["position"]
        assert math.dist(got, obj["position"]) < 0.01, (name, got, obj["position"])
    assert len(frame["detections"]) == len(truth)

