"""Object tracking: keep one id per object across frames (Hungarian assignment), even for twins.

Each frame, detections are matched to tracks in two rounds. First by a cost on predicted
position, size and class, gated so that only nearby objects of the same colour pair up;
then, for what is left, by appearance alone (an object the person carried far in one
frame). A detection that matches nothing is first offered to the dropped tracks (by
appearance, so an object back in view gets its old id), else starts a new track, reported
once seen twice.

What goes unseen depends on what the cameras show (`views`: their depth images). Hidden
objects (covered by the arm or another object, or out of view) stay where they were last
seen, their confidence halving every `half_life_s`, except a stack's lower blocks, which the
block resting on them vouches for. An object the camera sees through (its place empty,
`perception.visibility`) is missing: a leftover detection of its colour explains it better
and takes it over (it fell, or a person moved it), else after `miss_frames` such frames it
is dropped and listed in `vanished` for the system to say so. Without views (motion
capture) an unseen track is kept for a grace period, then dropped. A block seen where a
hidden one is believed stands on it (a tower's middle block, measured from its sides).

The hand: the held object moves with it, at the offset it had when the grasp closed, and
the camera's view of it (cut by the fingers, off its support) never moves it, unless that
view is whole (its known footprint): then it says where across the hand it sits
(`_regrip`). An object the hand covers (grasping it, or just letting go) keeps its pose.
The scene's own objects (seeded) keep the scene's sizes: perception moves them, it does not
resize them, and for a block or box a view that disagrees with that size is read for what
it shows (`perception.known_size`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import linear_sum_assignment

from marcer.perception.known_size import (
    FLAT_SIDED,
    PARTIAL_M,
    fit_known,
    footprint_key,
    shows_whole,
)
from marcer.perception.visibility import ROBOT_LABEL, DepthView, covered_by, seen_through
from marcer.scene.detection import Detection, Vec3

_FAR = 1e6
HAND_COVER_M = 0.04
"""How far beyond an object's footprint the hand still covers it from the cameras (m)."""
HAND_ABOVE_M = 0.15
"""How high over an object's top the hand still covers it (m)."""
OVERLAP_M = 0.01
"""How far two believed boxes may interpenetrate before one is put on the other (m)."""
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
    misses: int = 0
    """Frames in a row in which a camera saw through the place where it should be."""
    vouched_s: float = 0.0
    """When something seen last rested on it (a stack's lower block, hidden by the top one)."""
    known_size: bool = False
    """Its size is the scene's (seeded): perception moves it but never resizes it."""
    flat_sided: bool = False
    """A seeded block or box: what a camera sees of it, even cut short, bounds where it is
    (a round object's partial views are not boxes of it)."""
    before: Detection | None = None
    """The estimate before this frame's detection (which stands on which, in a tower)."""

    def predict(self, time_s: float) -> np.ndarray:
        """Where the object should be at time_s, moving as it did."""
        dt = min(max(time_s - self.last_seen_s, 0.0), 1.0)
        return np.asarray(self.last.position) + self.velocity * dt


class Tracker:
    """Associates detections over time and hands out stable ids."""

    def __init__(self, *, gate_m: float = 0.08, grace_s: float = 2.0, size_weight: float = 2.0,
                 kind_penalty_m: float = 0.02, reid_size_ratio: float = 0.3,
                 confirm_hits: int = 2, miss_frames: int = 3, half_life_s: float = 10.0):
        self.gate_m = gate_m
        """How far (m, beyond the prediction) a detection may be and still continue a track."""
        self.grace_s = grace_s
        """How long an unseen track is kept."""
        self.size_weight = size_weight
        self.kind_penalty_m = kind_penalty_m
        self.reid_size_ratio = reid_size_ratio
        self.confirm_hits = confirm_hits
        self.miss_frames = miss_frames
        """Frames seen through before a missing object is dropped (with views)."""
        self.half_life_s = half_life_s
        """How fast a hidden object's confidence halves (s)."""
        self.tracks: dict[str, Track] = {}
        self._frozen: set[str] = set()
        self.lost: dict[str, Track] = {}
        """Tracks past their grace period, kept to give an object its old id when it returns."""
        self.vanished: list[str] = []
        """Ids dropped because the cameras saw their places empty; the caller drains it."""
        self._grip: dict[str, np.ndarray] = {}
        """Held id → its centre's offset from the hand, fixed when the grasp closed."""
        self._hand: np.ndarray | None = None
        """The hand's position at the last update that was told it."""
        self._now = 0.0
        self._hand_now: np.ndarray | None = None
        self._views: dict[str, DepthView] = {}
        """This frame's camera images by camera name."""
        self._released: dict[str, float] = {}
        """Ids let go while the hand still covers them → their height when let go."""

    def seed(self, detections: Iterable[Detection], time_s: float = 0.0) -> None:
        """Start confirmed tracks for known objects (e.g. the scene file's), ids as given."""
        for d in detections:
            self.tracks[d.id] = Track(d.id, d, size_m=footprint_key(d.size_m),
                                      last_seen_s=time_s, vouched_s=time_s, known_size=True,
                                      flat_sided=d.kind in FLAT_SIDED)

    def _cost(self, tracks: list[Track], dets: list[Detection], time_s: float,
              gated: bool) -> np.ndarray:
        cost = np.full((len(tracks), len(dets)), _FAR)
        for i, t in enumerate(tracks):
            pred = t.predict(time_s)
            for j, d in enumerate(dets):
                if d.color != t.last.color:
                    continue
                dsize = np.abs(footprint_key(d.size_m) - t.size_m)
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
        raw = d
        if t.flat_sided and t.id not in self._frozen:
            d = fit_known(t.size_m, t.last, d)
        dt = time_s - t.last_seen_s
        if dt > 1e-6:
            v = (np.asarray(d.position) - np.asarray(t.last.position)) / dt
            t.velocity = 0.5 * t.velocity + 0.5 * v
        t.hits += 1
        covered = self._covered(t, raw)
        if covered or self._under_hand(t.last):
            # The fingers cover it (closing on it, or just let go), or the arm or what it
            # holds stands in front of it: what the camera sees is cut short. Keep the pose
            # it had, in which the grasp was planned or it was set down.
            x, y, z = t.last.position
            yaw = t.last.yaw_deg
            released = self._released.get(t.id)
            if released is not None and t.known_size:
                if not covered and shows_whole(t.size_m, raw):
                    # Where it came to rest across, if the robot hides none of it: the grip
                    # belief is a few mm off, and the release may push it.
                    x, y, yaw = d.position[0], d.position[1], d.yaw_deg
                # Let go a gap above its support, it fell onto it, by a gap at most. Where to,
                # the view says twice: from what it rests on and from its top. Each errs low
                # (a tower read as one column rests on the table; fingers cut the top off).
                h = float(t.size_m[2])
                rest = max(raw.bottom_z + h / 2, raw.top_z - h / 2)
                z = float(np.clip(rest, released - PARTIAL_M, released))
            d = replace(d, position=(x, y, z), yaw_deg=yaw)
        else:
            self._released.pop(t.id, None)
        if t.id not in self._frozen and not t.known_size:
            w = max(0.1, 1.0 / t.hits)  # a running mean that settles: sizes do not change
            t.size_m = (1 - w) * t.size_m + w * footprint_key(d.size_m)
        # Report the steadier mean size, its x/y in the order this frame measured them.
        lo, hi, h = (float(v) for v in t.size_m)
        size = (hi, lo, h) if d.size_m[0] >= d.size_m[1] else (lo, hi, h)
        t.before = t.last
        t.last = replace(d, id=t.id, size_m=size)
        t.last_seen_s = time_s
        t.vouched_s = time_s
        t.misses = 0
        t.confirmed = t.confirmed or t.hits >= self.confirm_hits

    def _under_hand(self, obj: Detection) -> bool:
        """Whether the hand (this frame's) is at or just above obj, covering it."""
        hand = self._hand_now
        if hand is None:
            return False
        reach = max(obj.size_m[0], obj.size_m[1]) / 2 + HAND_COVER_M
        return (math.hypot(hand[0] - obj.position[0], hand[1] - obj.position[1]) <= reach
                and obj.bottom_z <= hand[2] <= obj.top_z + HAND_ABOVE_M)

    def _covered(self, t: Track, d: Detection) -> bool:
        """Whether the robot, or what it holds, stands in front of part of t in the camera
        that gave d."""
        image = self._views.get(d.camera)
        return image is not None and covered_by(t.last, image, {ROBOT_LABEL, *self._frozen})

    def _new_id(self, d: Detection) -> str:
        base = f"{d.color} {d.kind}"
        if base not in self.tracks and base not in self.lost:
            return base
        n = 2
        while f"{base} {n}" in self.tracks or f"{base} {n}" in self.lost:
            n += 1
        return f"{base} {n}"

    def carry(self, track_id: str, position: Vec3, time_s: float) -> None:
        """The object is in the hand at position (the robot's own joints say so): move it
        with the hand, at the offset it had from the hand when the grasp closed (the hand's
        position then is the last one given to update; none given: no offset), so that
        planning sets it down where it really is and what the camera sees there keeps its id."""
        t = self.tracks.get(track_id)
        if t is None:
            return
        hand = np.asarray(position, dtype=float)
        if track_id not in self._grip:
            self._grip[track_id] = (np.zeros(3) if self._hand is None
                                    else np.asarray(t.last.position) - self._hand)
        p = hand + self._grip[track_id]
        t.last = replace(t.last, position=(float(p[0]), float(p[1]), float(p[2])),
                         timestamp_s=time_s)
        t.velocity = np.zeros(3)
        t.last_seen_s = time_s
        t.vouched_s = time_s
        t.misses = 0

    def update(self, detections: Iterable[Detection], time_s: float, *,
               keep: Iterable[str] = (), hand: Vec3 | None = None,
               views: Sequence[DepthView] = ()) -> list[Detection]:
        """Fold in one frame's detections; return every live track as a detection with its id.

        Tracks named in keep (the object in the gripper) never expire, keep their size and
        are moved only by the hand (`carry`) or a sensor that knows their id: hidden by the
        hand and lifted off its support, the object cannot be measured. hand: where the
        hand is now (kept to fix a grasp's offset). views: the depth images the detections
        came from; with them, an unseen object is kept until they show its place empty.
        """
        dets = list(detections)
        free = list(range(len(dets)))
        self._hand_now = None if hand is None else np.asarray(hand, dtype=float)
        self._views = {v.camera: v for v in views}
        for tid in self._frozen.difference(keep):
            if tid in self.tracks:
                self._released[tid] = self.tracks[tid].last.position[2]
        self._frozen = set(keep)
        for tid in self._frozen:
            self._released.pop(tid, None)
        self._grip = {k: v for k, v in self._grip.items() if k in self._frozen}
        # Ids a sensor already knows (motion capture markers) are trusted as they are.
        for j, d in enumerate(dets):
            if d.id and d.id in self.tracks:
                self._update_track(self.tracks[d.id], d, time_s)
                free.remove(j)
        seen = {dets[j].id for j in range(len(dets)) if j not in free} | self._frozen
        # Before any matching: a sliver of the held object must not pass for another
        # object of its colour (by size alone, in the ungated round).
        self._absorb_held(dets, free, time_s)
        for gated in (True, False):
            self._assign([t for t in self.tracks.values() if t.id not in seen], dets, free,
                         seen, time_s, gated)
        self._absorb_inside(dets, free, seen)
        missing = self._missing(seen, views, time_s) if views else []
        if views:
            self._stand_on_hidden(seen)
        # A missing object of this colour seen elsewhere: it fell, or was moved.
        self._assign(missing, dets, free, seen, time_s, gated=False, by_colour=True)
        # Objects unseen past the grace period are found again by how they look.
        for t in self._assign(list(self.lost.values()), dets, free, seen, time_s, False):
            del self.lost[t.id]
            t.velocity = np.zeros(3)
            self.tracks[t.id] = t
        for j in free:
            d = dets[j]
            tid = d.id or self._new_id(d)
            self.tracks[tid] = Track(tid, d.with_id(tid), size_m=footprint_key(d.size_m),
                                     last_seen_s=time_s, vouched_s=time_s,
                                     confirmed=self.confirm_hits <= 1)
        self._expire(views, time_s)
        self._now = time_s
        if hand is not None:
            self._hand = np.asarray(hand, dtype=float)
        return self.current()

    def _missing(self, seen: set[str], views: Sequence[DepthView], time_s: float) -> list[Track]:
        """Unseen tracks whose places the views show empty (their miss counts go up); the
        others are hidden, and a stack's lower block is vouched for by the one on it."""
        unseen = [t for t in self.tracks.values() if t.id not in seen]
        out = []
        for t in unseen:
            if seen_through(t.last, views):
                t.misses += 1
                out.append(t)
                continue
            t.misses = 0
            if any(_rests_on(self.tracks[s].last, t.last) for s in seen if s in self.tracks):
                t.vouched_s = time_s
        return out

    def _stand_on_hidden(self, seen: set[str]) -> None:
        """A block seen where a hidden one is believed cannot be inside it: it
        stands on it. The camera measures a tower's middle block from its sides, and its
        height from what it takes for its support; the belief of the block under it, seen
        before it was covered, says where its bottom is. Lowest first, so towers stack up."""
        order = sorted((t for t in self.tracks.values()
                        if t.id in seen and t.id not in self._frozen),
                       key=lambda t: t.last.bottom_z)
        lifted: set[str] = set()
        for t in order:
            for o in self.tracks.values():
                # What is seen now is never the base (its own measure may be the wrong one),
                # unless it was itself just put on a hidden block: towers stack up.
                if o is t or o.id in self._frozen or not o.confirmed or (
                        o.id in seen and o.id not in lifted):
                    continue
                top, below = t.last, o.last
                if t.before is None or t.before.bottom_z < below.top_z - OVERLAP_M:
                    continue  # it was not on it before this frame: maybe the lower one
                u, v = below.local_xy(top.position[0], top.position[1])
                if abs(u) > below.size_m[0] / 2 or abs(v) > below.size_m[1] / 2:
                    continue
                if (top.bottom_z < below.top_z - OVERLAP_M
                        and top.top_z > below.bottom_z + OVERLAP_M):
                    z = below.top_z + top.size_m[2] / 2
                    t.last = replace(top, position=(top.position[0], top.position[1], z))
                    lifted.add(t.id)

    def _expire(self, views: Sequence[DepthView], time_s: float) -> None:
        """Drop the tracks seen through for miss_frames frames (with views), and those
        unseen past the grace period (without views; with them, only the unconfirmed); a
        confirmed one is kept in `lost` for when it returns."""
        gone = [t for t in self.tracks.values() if t.id not in self._frozen and (
            (views and t.misses >= self.miss_frames)
            or ((not views or not t.confirmed) and time_s - t.last_seen_s > self.grace_s))]
        for t in gone:
            del self.tracks[t.id]
            if t.confirmed:
                self.lost[t.id] = t
                if t.misses >= self.miss_frames:
                    self.vanished.append(t.id)

    def _absorb_held(self, dets: list[Detection], free: list[int], time_s: float) -> None:
        """What the camera sees in the hand is the held object, whatever shape the fingers
        and the missing support make of it: it must not start a track of its own, nor
        continue another (a whole one re-measures its grip). A detection nearer another
        object of its colour is that one's."""
        for tid in self._frozen:
            held = self.tracks.get(tid)
            if held is None:
                continue
            others = [t.predict(time_s)[:2] for t in self.tracks.values()
                      if t.id not in self._frozen and t.last.color == held.last.color]
            hxy = np.asarray(held.last.position[:2])
            mine = []
            for j in list(free):
                d = dets[j]
                dist = float(np.linalg.norm(np.asarray(d.position[:2]) - hxy))
                if d.color != held.last.color or dist > self.gate_m:
                    continue
                if all(np.linalg.norm(np.asarray(d.position[:2]) - o) > dist for o in others):
                    free.remove(j)
                    mine.append(d)
            if len(mine) == 1:
                self._regrip(held, mine[0])

    def _regrip(self, held: Track, d: Detection) -> None:
        """A whole view of the held object (its known footprint, the fingers cutting none of
        it) says where it sits in the hand across: it may have been pushed as the fingers
        closed, or slid in a pour. Only x, y: below the hand nothing supports it, so what
        the camera makes of its height means nothing."""
        if not held.known_size or held.id not in self._grip or self._hand_now is None:
            return
        if not shows_whole(held.size_m, d):
            return
        grip = self._grip[held.id]
        seen = np.asarray(d.position[:2]) - self._hand_now[:2]
        if np.linalg.norm(seen - grip[:2]) <= PARTIAL_M:
            return  # within what a whole view's noise moves it: the grip stands
        grip[:2] = seen
        p = self._hand_now + grip
        held.last = replace(held.last, position=(float(p[0]), float(p[1]), float(p[2])))

    def _absorb_inside(self, dets: list[Detection], free: list[int], seen: set[str]) -> None:
        """A leftover detection centred inside an object of its colour seen in this frame,
        or one the robot stands in front of, is a piece of it (a sliver beside the hand, seen
        by one camera, made into a tall thin thing down to the table): it must not start an
        object of its own."""
        for j in list(free):
            d = dets[j]
            for t in self.tracks.values():
                b = t.last
                if not t.confirmed or b.color != d.color or (
                        t.id not in seen and not self._covered(t, d)):
                    continue
                u, v = b.local_xy(d.position[0], d.position[1])
                if (abs(u) <= b.size_m[0] / 2 and abs(v) <= b.size_m[1] / 2
                        and min(d.top_z, b.top_z) - max(d.bottom_z, b.bottom_z) > OVERLAP_M):
                    free.remove(j)
                    break

    def _assign(self, tracks: list[Track], dets: list[Detection], free: list[int],
                seen: set[str], time_s: float, gated: bool, by_colour: bool = False
                ) -> list[Track]:
        """Match tracks to the free detections; update the matched (removed from free).
        by_colour: any free detection of a track's colour will do, the nearest first."""
        pool = list(free)
        matched = []
        pairs = (self._match_colour(tracks, [dets[k] for k in pool]) if by_colour
                 else self._match(tracks, [dets[k] for k in pool], time_s, gated))
        for i, j in pairs:
            self._update_track(tracks[i], dets[pool[j]], time_s)
            seen.add(tracks[i].id)
            free.remove(pool[j])
            matched.append(tracks[i])
        return matched

    @staticmethod
    def _match_colour(tracks: list[Track], dets: list[Detection]) -> list[tuple[int, int]]:
        if not tracks or not dets:
            return []
        cost = np.full((len(tracks), len(dets)), _FAR)
        for i, t in enumerate(tracks):
            for j, d in enumerate(dets):
                if d.color == t.last.color:
                    cost[i, j] = float(np.linalg.norm(np.subtract(d.position, t.last.position)))
        rows, cols = linear_sum_assignment(cost)
        return [(int(i), int(j)) for i, j in zip(rows, cols, strict=True) if cost[i, j] < _FAR]

    def confidence(self, t: Track, time_s: float) -> float:
        """How sure the belief is of t now: its last detection's, halving while it is hidden
        (a stack's lower block counts as seen while something seen rests on it)."""
        unseen_s = max(time_s - max(t.last_seen_s, t.vouched_s), 0.0)
        return t.last.confidence * 0.5 ** (unseen_s / self.half_life_s)

    def current(self) -> list[Detection]:
        """The confirmed tracks as detections under their ids (timestamp: when last seen;
        confidence: decayed while hidden)."""
        now = self._now
        out = []
        for t in self.tracks.values():
            if not t.confirmed:
                continue
            c = self.confidence(t, now)
            out.append(t.last if c == t.last.confidence else replace(t.last, confidence=c))
        return out


def _rests_on(top: Detection, below: Detection) -> bool:
    """Whether top's underside sits on below's top face, over it."""
    if abs(top.bottom_z - below.top_z) > 0.015:
        return False
    u, v = below.local_xy(top.position[0], top.position[1])
    return abs(u) <= below.size_m[0] / 2 and abs(v) <= below.size_m[1] / 2
