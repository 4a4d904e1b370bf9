"""The one place that wires the parts together and owns the tick.

tick(): drain events → perceive → update the scene graph → rule monitor → dispatcher →
physics step → clock. Threads (audio, web server) only push events with submit() and read
snapshots; they never touch PyBullet.
"""

from __future__ import annotations

import queue
import time
from dataclasses import dataclass, field

from marcer.clock import SimClock, parse_start_time
from marcer.config import Settings
from marcer.errors import ErrorCode
from marcer.events import Approve, Audio, Event, MoveObject, Say
from marcer.scene.layout import Layout, Region
from marcer.scene.placement import Footprint, free_spot
from marcer.scene.relations import Relations, world_aabb
from marcer.scene.spec import SceneSpec
from marcer.sim.world import TIME_STEP_S, World

IDLE_SPEED_M_S = 0.01
"""Objects slower than this count as at rest when deciding the system is idle."""

# Parts that later issues add; until then the runner reports them as not implemented yet.
PARTS = {
    "language": "understanding what the person says (the language issue)",
    "rules": "the rule monitor (the rules issue)",
    "dispatch": "the action dispatcher (the planning and dispatch issue)",
    "speech": "speech to text (the speech issue)",
}


class MoveError(ValueError):
    """A person's move that cannot be done: unknown object or place, or no free spot."""


@dataclass
class Outcome:
    """What the last command, rule or action ended with, as the person is told."""

    error: ErrorCode | None = None
    reply: str = ""
    actions: list[tuple[str, ...]] = field(default_factory=list)


class System:
    """The whole robot system for one scene, advanced one physics step per tick."""

    def __init__(self, spec: SceneSpec, settings: Settings | None = None,
                 layout: Layout | None = None, realtime: bool = False):
        self.settings = settings or Settings()
        self.spec = spec
        self.layout = layout or Layout(spec)
        self.world = World(spec, layout=self.layout)
        self.clock = SimClock(start=parse_start_time(self.settings.start_time))
        self.events: queue.Queue[Event] = queue.Queue()
        self.outcome = Outcome()
        self.action_log: list[tuple[str, ...]] = []
        """Every primitive action executed, in order."""
        self.replies: list[str] = []
        self.parts: dict[str, object] = {}
        self.realtime = realtime
        """Pace ticks to wall time (demo) instead of running as fast as possible."""
        self._wall_start: float | None = None

    # -- inputs ---------------------------------------------------------------------------
    def submit(self, event: Event) -> None:
        """Queue an event from any thread; it is handled at the start of the next tick."""
        self.events.put(event)

    def missing(self, part: str) -> str | None:
        """Why a part cannot be used yet, or None when it is wired in."""
        if part in self.parts:
            return None
        return f"not implemented yet: {PARTS[part]}"

    # -- the loop -------------------------------------------------------------------------
    def tick(self) -> None:
        """Advance everything by one simulation step."""
        self._drain_events()
        self.world.step()
        self.clock.advance(TIME_STEP_S)

    def advance(self, seconds: float) -> None:
        """Tick for a span of simulated time."""
        for _ in range(max(0, round(seconds / TIME_STEP_S))):
            self.tick()
        if self.realtime:
            self._pace()

    def _pace(self) -> None:
        now = time.monotonic()
        if self._wall_start is None:
            self._wall_start = now - self.clock.sim_s
        ahead = self.clock.sim_s - (now - self._wall_start)
        if ahead > 0:
            time.sleep(ahead)

    def is_idle(self) -> bool:
        """Nothing queued, no action running, and the objects at rest."""
        return self.events.empty() and self.world.max_object_speed() < IDLE_SPEED_M_S

    def run_until_idle(self, timeout_s: float) -> bool:
        """Tick until idle or until timeout_s passes; return whether it became idle."""
        end = self.clock.sim_s + timeout_s
        while self.clock.sim_s < end:
            self.advance(0.05)
            if self.is_idle():
                return True
        return self.is_idle()

    def _drain_events(self) -> None:
        while True:
            try:
                event = self.events.get_nowait()
            except queue.Empty:
                return
            self._handle(event)

    def _handle(self, event: Event) -> None:
        if isinstance(event, MoveObject):
            self.move_object(event.object, event.to)
        elif isinstance(event, Say | Approve | Audio):
            part = "speech" if isinstance(event, Audio) else "language"
            self.outcome = Outcome(reply=self.missing(part) or "")

    # -- truth (tests and scenario expectations) -----------------------------------------
    def relations(self) -> Relations:
        """Physical relations over the true state right now."""
        return Relations(self.layout, self.world.state(), zones=self.world.zones)

    # -- the person acting on the world --------------------------------------------------
    def move_object(self, name: str, to: str | tuple[float, float]) -> None:
        """Move an object as a person would: onto a place at a free spot, or onto an object."""
        if name not in self.world.objects:
            raise MoveError(f"no object named {name!r}")
        dims = self.layout.placements[name].dims
        yaw = self.world.object_pose(name).yaw_deg
        x, y, z = self._drop_point(name, to, dims, yaw)
        self.world.teleport(name, (x, y, z + dims[2] / 2 + 0.001), yaw)

    def _drop_point(self, name: str, to: str | tuple[float, float],
                    dims: tuple[float, float, float], yaw: float) -> tuple[float, float, float]:
        if not isinstance(to, str):
            region = self.layout.region_at(to[0], to[1])
            if region is None:
                raise MoveError(f"[{to[0]:.2f}, {to[1]:.2f}] is not over any surface")
            return (to[0], to[1], region.top)
        if to in self.world.objects:
            if to == name:
                raise MoveError(f"cannot put {name!r} on itself")
            pos = self.world.object_pose(to).position
            top = float(world_aabb(self.world.object_state(to))[1][2])
            return (pos[0], pos[1], top)
        region, within = self._target_region(to)
        spot = free_spot(region, dims, yaw, self._occupied(name, region), within=within,
                         near=_center(within) if within else None)
        if spot is None:
            raise MoveError(f"no free spot for {name!r} on {to!r}")
        return (spot[0], spot[1], region.top)

    def _target_region(self, to: str) -> tuple[Region, tuple[float, float, float, float] | None]:
        if to in self.world.zones:
            zone = self.world.zones[to]
            region = (self.layout.regions.get(zone.on or "")
                      or self.layout.region_at(*zone.center))
            if region is None:
                raise MoveError(f"zone {to!r} is not over any surface")
            if region.kind == "area":
                region = self.layout.regions[region.parent or ""]
            hx, hy = zone.size[0] / 2, zone.size[1] / 2
            cx, cy = zone.center
            return region, (cx - hx, cx + hx, cy - hy, cy + hy)
        if to in self.layout.shelves:
            return self.layout.regions[self.layout.shelves[to].boards[0]], None
        region = self.layout.regions.get(to)
        if region is None:
            raise MoveError(f"no zone, surface, board, area or object named {to!r}")
        if region.kind == "area":
            return self.layout.regions[region.parent or ""], region.bounds
        return region, None

    def _occupied(self, name: str, region: Region) -> list[Footprint]:
        out = []
        for other in self.world.objects:
            if other == name:
                continue
            st = self.world.object_state(other)
            lo, hi = world_aabb(st)
            if hi[2] > region.top + 0.002 and lo[2] < region.top + 0.3:
                half = ((hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2)
                out.append(Footprint((st.position[0], st.position[1]), half))
        return out

    def close(self) -> None:
        """Release the simulator."""
        self.world.close()


def _center(b: tuple[float, float, float, float]) -> tuple[float, float]:
    return ((b[0] + b[1]) / 2, (b[2] + b[3]) / 2)

