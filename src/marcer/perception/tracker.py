"""Object tracking: keep one id per object across frames (Hungarian assignment), even for twins.

Each frame, detections are matched to tracks in two rounds. First by a cost on predicted
position, size and class, gated so that only nearby objects of the same colour pair up;
then, for what is left, by appearance alone (an object the person carried far in one
frame). A track that goes unseen is kept for a grace period, then dropped; a detection
that matches nothing is first offered to the dropped tracks (by appearance, so an object
back in view gets its old id), else starts a new track, reported once seen twice.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import linear_sum_assignment

from marcer.scene.detection import Detection

_FAR = 1e6


@dataclass
class Track:
    """One object the tracker believes in: its latest estimate and motion."""

    id: str
    last: Detection
    """The latest detection (under this track's id)."""
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    """Estimated velocity (m/s), for predicting where it is next."""
    size_m: np.ndarray = field(default_factory=lambda: np.zeros(3))
    """Size averaged over the frames it was seen in."""
    last_seen_s: float = 0.0
    hits: int = 1
    confirmed: bool = True

    def predict(self, time_s: float) -> np.ndarray:
        """Where the object should be at time_s, moving as it did."""
        dt = min(max(time_s - self.last_seen_s, 0.0), 1.0)
        return np.asarray(self.last.position) + self.velocity * dt


def _footprint_key(size: Iterable[float]) -> np.ndarray:
    """Extents with x and y sorted: the same box reads alike at any yaw."""
    s = list(size)
    return np.array([*sorted(s[:2]), s[2]])


class Tracker:
    """Associates detections over time and hands out stable ids."""

    def __init__(self, *, gate_m: float = 0.08, grace_s: float = 2.0, size_weight: float = 2.0,
                 kind_penalty_m: float = 0.02, reid_size_ratio: float = 0.3,
                 confirm_hits: int = 2):
        self.gate_m = gate_m
        """How far (m, beyond the prediction) a detection may be and still continue a track."""
        self.grace_s = grace_s
        """How long an unseen track is kept."""
        self.size_weight = size_weight
        self.kind_penalty_m = kind_penalty_m
        self.reid_size_ratio = reid_size_ratio
        self.confirm_hits = confirm_hits
        self.tracks: dict[str, Track] = {}
        self._frozen: set[str] = set()
        self.lost: dict[str, Track] = {}
        """Tracks past their grace period, kept to give an object its old id when it returns."""

    def seed(self, detections: Iterable[Detection], time_s: float = 0.0) -> None:
        """Start confirmed tracks for known objects (e.g. the scene file's), ids as given."""
        for d in detections:
            self.tracks[d.id] = Track(d.id, d, size_m=_footprint_key(d.size_m),
                                      last_seen_s=time_s)

    def _cost(self, tracks: list[Track], dets: list[Detection], time_s: float,
              gated: bool) -> np.ndarray:
        cost = np.full((len(tracks), len(dets)), _FAR)
        for i, t in enumerate(tracks):
            pred = t.predict(time_s)
            for j, d in enumerate(dets):
                if d.color != t.last.color:
                    continue
                dsize = np.abs(_footprint_key(d.size_m) - t.size_m)
                dist = float(np.linalg.norm(np.asarray(d.position) - pred))
                if gated and dist > self.gate_m:
                    continue
                if not gated and dsize.max() > self.reid_size_ratio * max(t.size_m.max(), 1e-3):
                    continue
                cost[i, j] = (dist + self.size_weight * float(dsize.sum())
                              + (self.kind_penalty_m if d.kind != t.last.kind else 0.0))
        return cost

    def _match(self, tracks: list[Track], dets: list[Detection], time_s: float,
               gated: bool) -> list[tuple[int, int]]:
        if not tracks or not dets:
            return []
        cost = self._cost(tracks, dets, time_s, gated)
        rows, cols = linear_sum_assignment(cost)
        return [(int(i), int(j)) for i, j in zip(rows, cols, strict=True) if cost[i, j] < _FAR]

    def _update_track(self, t: Track, d: Detection, time_s: float) -> None:
        dt = time_s - t.last_seen_s
        if dt > 1e-6:
            v = (np.asarray(d.position) - np.asarray(t.last.position)) / dt
            t.velocity = 0.5 * t.velocity + 0.5 * v
        t.hits += 1
        if t.id not in self._frozen:
            w = max(0.1, 1.0 / t.hits)  # a running mean that settles: sizes do not change
            t.size_m = (1 - w) * t.size_m + w * _footprint_key(d.size_m)
        # Report the steadier mean size, its x/y in the order this frame measured them.
        lo, hi, h = (float(v) for v in t.size_m)
        size = (hi, lo, h) if d.size_m[0] >= d.size_m[1] else (lo, hi, h)
        t.last = replace(d, id=t.id, size_m=size)
        t.last_seen_s = time_s
        t.confirmed = t.confirmed or t.hits >= self.confirm_hits

    def _new_id(self, d: Detection) -> str:
        base = f"{d.color} {d.kind}"
        if base not in self.tracks and base not in self.lost:
            return base
        n = 2
        while f"{base} {n}" in self.tracks or f"{base} {n}" in self.lost:
            n += 1
        return f"{base} {n}"

    def carry(self, track_id: str, position: tuple[float, float, float], time_s: float) -> None:
        """The object is in the hand: expect it where the hand is (the robot's own joints
        say so), so that what the camera sees there keeps this track's id."""
        t = self.tracks.get(track_id)
        if t is not None:
            t.last = replace(t.last, position=position, timestamp_s=time_s)
            t.velocity = np.zeros(3)
            t.last_seen_s = time_s

    def update(self, detections: Iterable[Detection], time_s: float, *,
               keep: Iterable[str] = ()) -> list[Detection]:
        """Fold in one frame's detections; return every live track as a detection with its id.

        Tracks named in keep (the object in the gripper) never expire and keep their size:
        hidden by the hand and lifted off its support, it cannot be measured.
        """
        dets = list(detections)
        free = list(range(len(dets)))
        self._frozen = set(keep)
        # Ids a sensor already knows (motion capture markers) are trusted as they are.
        for j, d in enumerate(dets):
            if d.id and d.id in self.tracks:
                self._update_track(self.tracks[d.id], d, time_s)
                free.remove(j)
        seen = {dets[j].id for j in range(len(dets)) if j not in free}
        for gated in (True, False):
            self._assign([t for t in self.tracks.values() if t.id not in seen], dets, free,
                         seen, time_s, gated)
        self._absorb_held(dets, free)
        # Objects unseen past the grace period are found again by how they look.
        for t in self._assign(list(self.lost.values()), dets, free, seen, time_s, False):
            del self.lost[t.id]
            t.velocity = np.zeros(3)
            self.tracks[t.id] = t
        for j in free:
            d = dets[j]
            tid = d.id or self._new_id(d)
            self.tracks[tid] = Track(tid, d.with_id(tid), size_m=_footprint_key(d.size_m),
                                     last_seen_s=time_s, confirmed=self.confirm_hits <= 1)
        for t in [t for t in self.tracks.values()
                  if time_s - t.last_seen_s > self.grace_s and t.id not in self._frozen]:
            del self.tracks[t.id]
            if t.confirmed:
                self.lost[t.id] = t
        return self.current()

    def _absorb_held(self, dets: list[Detection], free: list[int]) -> None:
        """What the camera sees in the hand is the held object, whatever shape the fingers
        and the missing support make of it: it must not start a track of its own."""
        for tid in self._frozen:
            held = self.tracks.get(tid)
            if held is None:
                continue
            hx, hy = held.last.position[0], held.last.position[1]
            for j in [k for k in free if dets[k].color == held.last.color and math.hypot(
                    dets[k].position[0] - hx, dets[k].position[1] - hy) <= self.gate_m]:
                free.remove(j)

    def _assign(self, tracks: list[Track], dets: list[Detection], free: list[int],
                seen: set[str], time_s: float, gated: bool) -> list[Track]:
        """Match tracks to the free detections; update the matched (removed from free)."""
        pool = list(free)
        matched = []
        for i, j in self._match(tracks, [dets[k] for k in pool], time_s, gated):
            self._update_track(tracks[i], dets[pool[j]], time_s)
            seen.add(tracks[i].id)
            free.remove(pool[j])
            matched.append(tracks[i])
        return matched

    def current(self) -> list[Detection]:
        """The confirmed tracks as detections under their ids (timestamp: when last seen)."""
        return [t.last for t in self.tracks.values() if t.confirmed]
