"""Scene + goal → a PDDL problem of the tabletop domain, with free slots to set things aside.

The input is the robot's belief as plain data (what the scene graph holds), never the
simulator. Slots are free spots computed from that geometry: where each object rests now,
spots inside the places the goal names, and spare spots on the tables for putting things
aside (the Baxter system's temporary location, with as many spots as the plan needs).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources

from marcer.planning.goals import Goal, Literal
from marcer.scene.layout import Region, ZoneBox, footprint_half_extents
from marcer.scene.placement import Footprint, free_spot
from marcer.scene.spec import Vec2, Vec3

STACKABLE_KINDS = frozenset({"block", "box", "cylinder"})
"""Objects with a flat, rigid top that others may rest on."""
TOP_HEAVY_KINDS = frozenset({"cup", "bottle"})
"""Never put on another object: tall, narrow, or holding liquid."""


class GoalError(ValueError):
    """A goal literal that cannot hold in this scene; names the literal."""

    def __init__(self, literal: Literal | str, reason: str):
        self.literal = str(literal)
        super().__init__(f"{literal}: {reason}")


@dataclass(frozen=True)
class Thing:
    """A movable object as the planner sees it."""

    name: str
    kind: str
    position: Vec3
    yaw_deg: float
    dims: Vec3
    support: str | None
    """The object or region it rests on directly; None while held."""

    @property
    def stackable(self) -> bool:
        """Whether others may rest on it."""
        return self.kind in STACKABLE_KINDS

    @property
    def radius(self) -> float:
        """Half the largest horizontal extent of its footprint at its yaw."""
        return max(footprint_half_extents(self.dims, self.yaw_deg))


@dataclass(frozen=True)
class PlanningInput:
    """Everything the task planner reads: things, who is held, and the static places."""

    things: dict[str, Thing]
    held: str | None
    regions: dict[str, Region]
    """Tables, trays, shelf boards and areas."""
    zones: dict[str, ZoneBox] = field(default_factory=dict)
    shelves: dict[str, tuple[str, ...]] = field(default_factory=dict)
    """Shelf name → its boards, lowest first."""


@dataclass(frozen=True)
class Slot:
    """A spot on a support region where one object can rest."""

    name: str
    support: str
    """The region with geometry (table, tray, board) under the spot."""
    xy: Vec2
    radius: float
    """The largest footprint half-extent that fits here."""
    places: frozenset[str]
    """Every region, area and zone the spot counts as being in."""


@dataclass
class Problem:
    """A generated PDDL problem and how to read its names back."""

    text: str
    goal: Goal
    slots: dict[str, Slot]
    names: dict[str, str]
    """PDDL identifier → scene name, for objects and slots' places."""

    def scene_name(self, ident: str) -> str:
        """The scene name for a PDDL identifier (slots read as their support region)."""
        if ident in self.slots:
            return self.slots[ident].support
        return self.names.get(ident, ident)


def domain_text() -> str:
    """The tabletop PDDL domain shipped with the package."""
    return resources.files("marcer.planning").joinpath("tabletop.pddl").read_text()


def pddl_name(name: str) -> str:
    """A scene name as a PDDL identifier ("red block 1" → "red-block-1")."""
    ident = re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")
    return ident if ident and ident[0].isalpha() else f"o-{ident}"


Reachable = Callable[[Region, Vec2], bool]


def _default_reachable(region: Region, xy: Vec2) -> bool:
    return 0.25 <= math.hypot(*xy) <= 0.80


class ProblemBuilder:
    """Builds the PDDL problem for one belief and one goal."""

    def __init__(self, state: PlanningInput, *, spare_slots: int = 3,
                 reachable: Reachable = _default_reachable):
        self.state = state
        self.spare_slots = spare_slots
        self.reachable = reachable
        self.slots: dict[str, Slot] = {}
        self.at: dict[str, str] = {}
        """Thing → the slot it rests at now."""
        self._blocked: list[Footprint] = []
        """Spots the robot cannot reach: kept as obstacles so the search moves past them."""
        self._slot_size = max((t.radius for t in state.things.values()), default=0.03)

    # -- places and slots -----------------------------------------------------------------
    def places_of(self, support: str, xy: Vec2, z_center: float) -> frozenset[str]:
        """Every region, area and zone a resting point counts as being in."""
        out = {support}
        for r in self.state.regions.values():
            if r.kind == "area" and r.parent == support and r.contains_xy(*xy):
                out.add(r.name)
        for z in self.state.zones.values():
            if z.contains(xy[0], xy[1], z_center):
                out.add(z.name)
        for shelf, boards in self.state.shelves.items():
            if support in boards:
                out.add(shelf)
        return frozenset(out)

    def _new_slot(self, support: str, xy: Vec2, radius: float) -> Slot:
        region = self.state.regions[support]
        slot = Slot(f"slot-{len(self.slots) + 1}", support, xy, radius,
                    self.places_of(support, xy, region.top + 0.02))
        self.slots[slot.name] = slot
        return slot

    def _occupied(self, support: str) -> list[Footprint]:
        fps = [Footprint((t.position[0], t.position[1]), footprint_half_extents(t.dims, t.yaw_deg))
               for t in self.state.things.values() if t.support == support]
        fps += [Footprint(s.xy, (s.radius, s.radius)) for s in self.slots.values()
                if s.support == support]
        return fps + self._blocked

    def _free_slot_in(self, place: str, size: float | None = None) -> Slot | None:
        """A new free slot of half-size `size` (default: the largest object) inside a place."""
        region, within = self._support_for(place)
        if region is None:
            return None
        size = size or self._slot_size
        for _ in range(8):  # step past spots that the robot cannot reach
            spot = free_spot(region, (2 * size, 2 * size, 0.05), 0.0, self._occupied(region.name),
                             within=within, clearance_m=0.015)
            if spot is None:
                return None
            if self.reachable(region, spot):
                return self._new_slot(region.name, spot, size)
            self._blocked.append(Footprint(spot, (size, size)))
        return None

    def _support_for(self, place: str) -> tuple[Region | None,
                                                tuple[float, float, float, float] | None]:
        st = self.state
        if place in st.zones:
            z = st.zones[place]
            hx, hy = z.size[0] / 2, z.size[1] / 2
            bounds = (z.center[0] - hx, z.center[0] + hx, z.center[1] - hy, z.center[1] + hy)
            under = [r for r in st.regions.values() if r.kind != "area"
                     and r.contains_xy(*z.center) and abs(r.top - z.bottom) < 0.03]
            return (under[0] if under else None), bounds
        region = st.regions.get(place)
        if region is not None and region.kind == "area":
            return st.regions.get(region.parent or ""), region.bounds
        return region, None

    # -- the problem ----------------------------------------------------------------------
    def build(self, goal: Goal) -> Problem:
        """The PDDL problem text for the goal, or GoalError naming a literal that cannot hold."""
        st = self.state
        for t in st.things.values():
            if t.support in st.regions:
                self.at[t.name] = self._new_slot(t.support, (t.position[0], t.position[1]),
                                                 t.radius + 0.005).name
        goal_facts = [self._goal_fact(lit) for lit in goal.literals]
        tables = sorted((r for r in st.regions.values() if r.kind in ("table", "tray")),
                        key=lambda r: -r.size[0] * r.size[1])
        spare = 0
        for region in tables:
            while spare < self.spare_slots and self._free_slot_in(region.name):
                spare += 1
        names = {pddl_name(n): n for n in st.things}
        return Problem(self._text(goal_facts), goal, self.slots, names)

    def _goal_fact(self, lit: Literal) -> str:
        facts = self._positive_facts(lit)
        if lit.negated:
            return " ".join(f"(not {f})" for f in facts) if facts else ""
        if len(facts) != 1:
            raise GoalError(lit, "cannot be expressed")
        return facts[0]

    def _positive_facts(self, lit: Literal) -> list[str]:
        st = self.state
        if lit.predicate == "handempty":
            return ["(handempty)"]
        a = lit.args[0]
        if a not in st.things:
            raise GoalError(lit, f"there is no object {a!r}")
        if lit.predicate in ("clear", "holding"):
            return [f"({lit.predicate} {pddl_name(a)})"]
        b = lit.args[1]
        if lit.predicate == "on" and b in st.things:
            if a == b:
                raise GoalError(lit, "an object cannot be on itself")
            if not self._can_stack(st.things[a], st.things[b]):
                raise GoalError(lit, f"{a} cannot rest on {b}, a {st.things[b].kind}")
            return [f"(on {pddl_name(a)} {pddl_name(b)})"]
        if b not in self._all_places():
            raise GoalError(lit, f"there is no place {b!r}")
        if lit.negated:
            return [f"(at {pddl_name(a)} {s.name})" for s in self.slots.values() if b in s.places]
        return [self._placement_fact(lit, a, b)]

    def _placement_fact(self, lit: Literal, a: str, place: str) -> str:
        current = self.at.get(a)
        if current and place in self.slots[current].places:
            return f"(at {pddl_name(a)} {current})"
        if lit.predicate == "in":
            support = self.state.things[a].support
            if support in self.state.things and self._rests_in(support, place):
                return f"(on {pddl_name(a)} {pddl_name(support)})"
        targets = [place] if place not in self.state.shelves else list(self.state.shelves[place])
        for target in targets:
            slot = self._free_slot_in(target, self.state.things[a].radius + 0.005)
            if slot is not None:
                return f"(at {pddl_name(a)} {slot.name})"
        raise GoalError(lit, f"there is no free spot for {a} on {place} that the robot can reach")

    def _rests_in(self, name: str, place: str) -> bool:
        t = self.state.things[name]
        if t.support in self.state.things:
            return self._rests_in(t.support, place)
        slot = self.at.get(name)
        return slot is not None and place in self.slots[slot].places

    def _all_places(self) -> set[str]:
        return set(self.state.regions) | set(self.state.zones) | set(self.state.shelves)

    @staticmethod
    def _can_stack(x: Thing, y: Thing) -> bool:
        top = max(y.dims[0], y.dims[1])
        return (x.name != y.name and y.stackable and x.kind not in TOP_HEAVY_KINDS
                and min(x.dims[0], x.dims[1]) <= 1.3 * top)

    def _fits(self, t: Thing, s: Slot) -> bool:
        return t.radius <= s.radius + 1e-3

    def _text(self, goal_facts: list[str]) -> str:
        st = self.state
        things = st.things.values()
        stackable = " ".join(pddl_name(t.name) for t in things if t.stackable)
        items = " ".join(pddl_name(t.name) for t in things if not t.stackable)
        init = ["(handempty)"] if st.held is None else [f"(holding {pddl_name(st.held)})"]
        carrying = {t.support for t in things if t.support in st.things}
        for t in things:
            n = pddl_name(t.name)
            if t.name in self.at:
                init.append(f"(at {n} {self.at[t.name]})")
            elif t.support in st.things:
                init.append(f"(on {n} {pddl_name(t.support)})")
            if t.name not in carrying and t.name != st.held:
                init.append(f"(clear {n})")
            init += [f"(fits {n} {s.name})" for s in self.slots.values() if self._fits(t, s)]
            init += [f"(can-stack {n} {pddl_name(o.name)})" for o in things
                     if self._can_stack(t, o)]
        occupied = set(self.at.values())
        init += [f"(free {s})" for s in self.slots if s not in occupied]
        objects = []
        if stackable:
            objects.append(f"{stackable} - stackable")
        if items:
            objects.append(f"{items} - item")
        if self.slots:
            objects.append(" ".join(self.slots) + " - slot")
        lines = ["(define (problem tabletop-goal) (:domain tabletop)",
                 "  (:objects " + "\n    ".join(objects) + ")",
                 "  (:init " + "\n    ".join(init) + ")",
                 "  (:goal (and " + " ".join(f for f in goal_facts if f) + ")))"]
        return "\n".join(lines) + "\n"


def build_problem(state: PlanningInput, goal: Goal, *, spare_slots: int = 3,
                  reachable: Reachable = _default_reachable) -> Problem:
    """The PDDL problem for a goal over a belief (GoalError for a literal that cannot hold)."""
    return ProblemBuilder(state, spare_slots=spare_slots, reachable=reachable).build(goal)
