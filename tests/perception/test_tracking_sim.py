"""RGB-D perception and the tracker together in the simulator: the red twins swap places."""

from __future__ import annotations

import pytest

from marcer.bench.perception_scenes import match
from marcer.language.spatial import PersonView
from marcer.perception import RgbdPerception, Tracker
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.sim.world import World
from tests.conftest import SCENES


@pytest.mark.slow
def test_twins_keep_their_ids_through_100_frames_of_motion() -> None:
    spec = load_scene(SCENES / "twins.yaml")
    with World(spec) as world:
        graph = SceneGraph(spec, world.layout)
        tracker = Tracker()
        tracker.seed(graph.detections())
        mode = RgbdPerception(world)
        for k in range(1, 101):
            s = k / 100
            # They pass each other in the gaps between the green blocks, turning as they go.
            world.teleport("red block 1", (0.5 - 0.01 * min(1.0, 10 * s), -0.25 + 0.5 * s, 0.025),
                           yaw_deg=40 * s)
            world.teleport("red block 2", (0.5 + 0.075 * min(1.0, 10 * s), 0.25 - 0.5 * s, 0.025),
                           yaw_deg=-25 * s)
            t = 0.2 * k
            tracks = tracker.update(mode.detect(), t)
            graph.update(tracks, t)
            pairs = dict(match(world.state().objects, tracks))
            for twin in ("red block 1", "red block 2"):
                assert tracks[pairs[twin]].id == twin, f"frame {k}: {twin} lost its id"
        assert graph.object("red block 1").position[1] > 0.2
        assert graph.object("red block 2").position[1] < -0.2
        assert graph.support_of("red block 1") == "table"
        # Now red block 2 is on the person's left.
        assert PersonView(graph).extreme("leftmost", graph.objects(color="red")) == "red block 2"
