"""Perception: modes that turn the world into detections (mocap, rgbd); a tracker names them.

Wiring, once per scene and then at each tick (what `system.py` does)::

    graph = SceneGraph(spec, world.layout)          # the belief, from the scene file
    mode = create_mode("rgbd", world)               # a name in marcer.plugins.PERCEPTION_MODES
    tracker = Tracker()
    tracker.seed(graph.detections())                # ids = the scene's object names
    ...
    if mode.due(world.time_s):                      # the mode's own rate (rate_hz)
        if graph.held():                            # in the hand: where the joints say
            tracker.carry(graph.held(), hand_xyz, world.time_s)
        tracks = tracker.update(mode.detect(), world.time_s, keep=[h for h in [graph.held()] if h],
                                hand=hand_xyz, views=mode.views())  # depth: hidden or gone?
        graph.update(tracks, world.time_s)          # relations recomputed from perceived poses
    graph.set_held(name_or_none)                    # from the robot's own grasp state
"""

from marcer.perception.base import PerceptionMode, create_mode
from marcer.perception.cameras import head_camera
from marcer.perception.mocap import MocapPerception
from marcer.perception.rgbd import RgbdConfig, RgbdPerception, RgbdPipeline
from marcer.perception.tracker import Track, Tracker
from marcer.scene.detection import Detection

__all__ = ["Detection", "MocapPerception", "PerceptionMode", "RgbdConfig", "RgbdPerception",
           "RgbdPipeline", "Track", "Tracker", "create_mode", "head_camera"]
