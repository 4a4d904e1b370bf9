"""The wire formats without a master: envelopes, the core's data as JSON, the graph mirror."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace

import pytest

from marcer.actions import Action
from marcer.errors import ErrorCode, Failure
from marcer.planning.goals import parse_goal
from marcer.ros.codec import (
    action_from_wire,
    action_to_wire,
    detection_from_wire,
    detection_to_wire,
    failure_from_wire,
    failure_to_wire,
    state_from_wire,
    state_to_wire,
)
from marcer.ros.envelope import MAX_PAYLOAD_BYTES, SCHEMA_VERSION, WireError, decode, encode
from marcer.ros.mirror import apply_state, graph_state
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from tests.ros.conftest import ROOT, SCENE


def test_an_envelope_round_trips_and_names_its_schema_and_version() -> None:
    text = encode("goal", {"id": "a", "actions": []})
    doc = json.loads(text)
    assert (doc["schema"], doc["version"]) == ("marcer/goal", SCHEMA_VERSION)
    assert decode(text, "goal") == {"id": "a", "actions": []}


@pytest.mark.parametrize("text, why", [
    ("stack the red block", "not JSON"),
    ("[1, 2]", "expected a JSON object"),
    (json.dumps({"schema": "marcer/cancel", "version": 1, "data": {}}), "expected 'marcer/goal'"),
    (json.dumps({"schema": "marcer/goal", "version": 2, "data": {}}), "version 2"),
    (json.dumps({"schema": "marcer/goal", "version": 1}), "no 'data'"),
    ("x" * (MAX_PAYLOAD_BYTES + 1), "over the"),
])
def test_a_bad_envelope_says_what_is_wrong(text: str, why: str) -> None:
    with pytest.raises(WireError, match=why):
        decode(text, "goal")


def test_actions_keep_every_field_on_the_wire() -> None:
    for a in [Action("pick", "red block"), Action("place", "table", xy=(0.5, -0.1)),
              Action("achieve", goal=parse_goal("on(red block, blue block), clear(red block)")),
              Action("wave")]:
        assert action_from_wire(json.loads(json.dumps(action_to_wire(a)))) == a
    with pytest.raises(ValueError, match="unknown action 'fly'"):
        action_from_wire({"op": "fly", "target": "moon"})
    with pytest.raises(ValueError, match="2 numbers"):
        action_from_wire({"op": "place", "target": "table", "xy": [1]})


def test_detections_states_and_failures_round_trip() -> None:
    g = SceneGraph(load_scene(SCENE))
    for d in g.detections():
        assert detection_from_wire(json.loads(json.dumps(detection_to_wire(d)))) == d
    from marcer.scene.graph import belief_state

    state = belief_state(g)
    back = state_from_wire(json.loads(json.dumps(state_to_wire(state))))
    assert back.objects == state.objects and back.time_s == state.time_s
    f = Failure(ErrorCode.GRASP_FAILED, "red block", "slipped")
    assert failure_from_wire(failure_to_wire(f)) == f
    assert failure_from_wire(None) is None
    with pytest.raises(ValueError):
        failure_from_wire({"code": "NOT_A_CODE"})


def test_a_mirror_rebuilds_the_same_belief_zones_and_held_object() -> None:
    spec = load_scene(SCENE)
    master, mirror = SceneGraph(spec), SceneGraph(spec)
    master.set_zone("zone 1", (0.7, -0.3), (0.12, 0.12, 0.1), "table")
    moved = [replace(d, position=(0.70, -0.30, d.position[2] - 0.05))
             if d.id == "green block" else d for d in master.detections()]
    master.update(moved, 3.0)
    master.set_held("blue block")
    apply_state(mirror, json.loads(json.dumps(graph_state(master))))
    assert mirror.edges() == master.edges()
    assert mirror.held() == "blue block" and mirror.time_s == 3.0
    assert "green block" in mirror.objects_in("zone 1")
    master.remove_zone("zone 1")
    master.set_held(None)
    apply_state(mirror, graph_state(master))
    assert "zone 1" not in mirror.zones and mirror.held() is None
    assert mirror.edges() == master.edges()


def test_a_payload_that_does_not_fit_changes_nothing_in_the_mirror() -> None:
    spec = load_scene(SCENE)
    master, mirror = SceneGraph(spec), SceneGraph(spec)
    master.set_zone("zone 1", (0.7, -0.3), (0.12, 0.12, 0.1), "table")
    apply_state(mirror, graph_state(master))
    before = mirror.snapshot()
    bad = graph_state(master)
    bad["zones"] = []
    bad["detections"][0]["position"] = [1, 2]
    with pytest.raises(ValueError):
        apply_state(mirror, bad)
    assert mirror.snapshot() == before


def test_the_json_service_type_is_a_proper_ros_service() -> None:
    import genmsg
    import genmsg.gentools
    import genmsg.msg_loader

    from marcer.ros.wire import SRV_TEXT, json_call_type

    srv = json_call_type()
    ctx = genmsg.MsgContext.create_default()
    spec = genmsg.msg_loader.load_srv_from_string(ctx, SRV_TEXT, "marcer_msgs/JsonCall")
    assert srv._type == "marcer_msgs/JsonCall"
    assert srv._md5sum == genmsg.gentools.compute_md5(ctx, spec)
    assert srv._request_class(json="{}").json == "{}"


@pytest.mark.parametrize("argv, message", [
    (["sim"], "--scene FILE is required"),
    (["call", "/no/such/service"], "unknown service '/no/such/service'"),
    (["call", "/rule_monitor/list", "{not json"], "the request is not JSON"),
])
def test_the_ros_command_refuses_bad_arguments_clearly(argv: list[str], message: str) -> None:
    out = subprocess.run([sys.executable, "-m", "marcer.cli", "ros", *argv], cwd=ROOT,
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert message in out.stderr
