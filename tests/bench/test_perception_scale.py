"""The perception suite at scale: wide-table scenes of many objects, and their frame times."""

from __future__ import annotations

import math

import pytest

from marcer.bench import Progress
from marcer.bench.perception import scale_metrics
from marcer.bench.perception_scenes import WIDE_REACH_M, random_scene


def test_wide_scenes_place_every_object_within_reach() -> None:
    spec = random_scene(2000, n_objects=64, wide=True)
    assert len(spec.objects) == 64
    names = {o.name for o in spec.objects}
    assert sum(o.on in names for o in spec.objects) >= 8  # stacks too
    assert all(math.hypot(*o.at) <= WIDE_REACH_M for o in spec.objects if o.at is not None)
    assert random_scene(2000, n_objects=64, wide=True) == spec


@pytest.mark.slow
def test_scale_metrics_report_scores_and_frame_times() -> None:
    metrics = scale_metrics([16], [2000], Progress(), frames=2)
    rows = {m.name: m for m in metrics}
    assert {"recall", "precision", "pipeline_ms_median", "tracker_ms_median",
            "scene_graph_ms_median"} <= rows.keys()
    assert all(m.params["objects"] == 16 for m in metrics)
    assert rows["recall"].value >= 0.95 and rows["recall"].params["noise_mm"] == 0.0
    assert rows["scene_graph_ms_median"].value > 0
