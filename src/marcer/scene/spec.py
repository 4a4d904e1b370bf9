"""Scene file models (YAML → pydantic) with errors that name the file, the entry and the field."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from marcer.yamlio import load_yaml

if TYPE_CHECKING:
    from marcer.scene.layout import Layout

NAMED_COLORS: dict[str, tuple[float, float, float]] = {
    "red": (0.85, 0.1, 0.1),
    "green": (0.1, 0.7, 0.15),
    "blue": (0.1, 0.25, 0.9),
    "yellow": (0.95, 0.85, 0.1),
    "orange": (1.0, 0.5, 0.05),
    "purple": (0.5, 0.15, 0.7),
    "pink": (1.0, 0.45, 0.7),
    "cyan": (0.1, 0.8, 0.85),
    "brown": (0.5, 0.3, 0.1),
    "gray": (0.5, 0.5, 0.5),
    "white": (0.95, 0.95, 0.95),
    "black": (0.08, 0.08, 0.08),
}

SurfaceKind = Literal["table", "shelf", "tray", "area"]
ObjectKind = Literal["block", "box", "cylinder", "cup", "bottle", "sponge"]
BOX_KINDS: frozenset[str] = frozenset({"block", "box", "sponge"})
ROUND_KINDS: frozenset[str] = frozenset({"cylinder", "cup", "bottle"})
CONTAINER_KINDS: frozenset[str] = frozenset({"cup", "bottle"})
"""What can be poured from or into."""
# Nothing is stacked on these in a scene file: their tops are round, open or soft.
NOT_SUPPORTING_KINDS: frozenset[str] = frozenset({"cup", "bottle", "sponge"})

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]


def _clean_name(value: str) -> str:
    name = " ".join(str(value).split()).lower()
    if not any(c.isalnum() for c in name):  # empty, or only marks and zero-width spaces
        raise ValueError("a name must have a letter or digit")
    return name


MAX_ABS_VALUE = 1_000.0
"""No length (m), mass (kg) or angle (deg) in a tabletop scene comes near this."""


def _bounded(value: Any) -> Any:
    numbers = value if isinstance(value, tuple | list) else [value]
    if any(isinstance(v, float | int) and abs(v) > MAX_ABS_VALUE for v in numbers):
        raise ValueError(f"numbers must lie within ±{MAX_ABS_VALUE:g}")
    return value


class _Model(BaseModel):
    # NaN and inf compare false with every bound, so they would slip past each check below.
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    _numbers = field_validator("*")(_bounded)


class UserSpec(_Model):
    """Where the person stands; "left", "right", "far" and "close" are as they see it."""

    position: Vec2 = (1.2, 0.0)


class LevelSpec(_Model):
    """One board of a shelf; a board is a surface of its own."""

    name: str
    top: float = Field(ge=0.0)
    depth: float | None = Field(default=None, gt=0.0)
    aliases: list[str] = []

    _name = field_validator("name")(_clean_name)


class SurfaceSpec(_Model):
    """A table, shelf, tray or marked area that objects rest on."""

    name: str
    aliases: list[str] = []
    kind: SurfaceKind
    center: Vec2
    size: Vec2
    top: float = 0.0
    levels: list[LevelSpec] | None = None
    on: str | None = None

    _name = field_validator("name")(_clean_name)

    @field_validator("size")
    @classmethod
    def _positive(cls, v: Vec2) -> Vec2:
        if min(v) <= 0:
            raise ValueError("both extents must be positive")
        return v


class ZoneSpec(_Model):
    """A virtual box the person can create and drag (a MARCER zone)."""

    name: str
    aliases: list[str] = []
    on: str | None = None
    center: Vec2
    size: Vec3

    _name = field_validator("name")(_clean_name)

    @field_validator("size")
    @classmethod
    def _positive(cls, v: Vec3) -> Vec3:
        if min(v) <= 0:
            raise ValueError("all three extents must be positive")
        return v


class ObjectSpec(_Model):
    """A movable object: what it is, what it looks like and where it starts."""

    name: str
    kind: ObjectKind
    color: str | Vec3
    size: float | list[float]
    on: str
    at: Vec2 | None = None
    yaw: float = 0.0
    mass: float | None = Field(default=None, gt=0.0)
    friction: float | None = Field(default=None, gt=0.0)
    categories: list[str] = []
    aliases: list[str] = []
    contains: str | None = None

    _name = field_validator("name")(_clean_name)
    _on = field_validator("on")(_clean_name)

    @field_validator("color")
    @classmethod
    def _known_color(cls, v: str | Vec3) -> str | Vec3:
        if isinstance(v, str):
            if v.lower() not in NAMED_COLORS:
                known = ", ".join(NAMED_COLORS)
                raise ValueError(f"unknown colour {v!r} (expected one of {known}, or [r, g, b])")
            return v.lower()
        if not all(0.0 <= c <= 1.0 for c in v):
            raise ValueError(f"colour {list(v)} must have r, g, b each in 0..1")
        return v

    @property
    def rgb(self) -> Vec3:
        """The colour as r, g, b in 0..1."""
        return NAMED_COLORS[self.color] if isinstance(self.color, str) else self.color

    @property
    def color_name(self) -> str:
        """The colour's name, or the nearest named colour for an r, g, b triple."""
        if isinstance(self.color, str):
            return self.color
        r, g, b = self.color
        return min(
            NAMED_COLORS,
            key=lambda n: sum((a - c) ** 2
                              for a, c in zip(NAMED_COLORS[n], (r, g, b), strict=True)),
        )

    @property
    def dims(self) -> Vec3:
        """Bounding extents x, y, z in the object's own frame (cylinders: d, d, h)."""
        s = self.size
        if isinstance(s, int | float):
            return (float(s), float(s), float(s))
        if self.kind in ROUND_KINDS:
            return (s[0], s[0], s[1])
        return (s[0], s[1], s[2])


CameraKind = Literal["fixed", "wrist"]
CameraPlace = Literal["person", "overhead"]


class CameraNoiseSpec(_Model):
    """What a depth sensor gets wrong: Gaussian noise per pixel, and pixels with no reading."""

    depth_sd: float = Field(default=0.0, ge=0.0, le=0.05)
    dropout: float = Field(default=0.0, ge=0.0, lt=1.0)


class CameraSpecEntry(_Model):
    """An RGB-D camera: fixed (looking at the surfaces) or on the robot's wrist (its TCP)."""

    name: str
    kind: CameraKind = "fixed"
    place: CameraPlace | None = None
    """A fixed camera framed automatically: at the person's side, or (nearly) overhead."""
    eye: Vec3 | None = None
    target: Vec3 | None = None
    """Look-at pose of a fixed camera (world frame), instead of place."""
    offset: Vec3 = (0.0, 0.0, -0.10)
    """A wrist camera's position in the TCP frame (m): behind the fingertips, looking along
    the approach axis."""
    resolution: tuple[int, int] = (320, 240)
    fov: float = Field(default=55.0, gt=5.0, lt=150.0)
    """Vertical field of view (deg), square pixels, principal point at the centre."""
    intrinsics: tuple[float, float, float, float] | None = None
    """fx, fy, cx, cy in pixels (overrides fov)."""
    noise: CameraNoiseSpec = CameraNoiseSpec()

    _name = field_validator("name")(_clean_name)

    @field_validator("resolution")
    @classmethod
    def _pixels(cls, v: tuple[int, int]) -> tuple[int, int]:
        if not (16 <= v[0] <= 4096 and 16 <= v[1] <= 4096):
            raise ValueError("width and height must each be 16..4096 pixels")
        return v

    @field_validator("intrinsics")
    @classmethod
    def _focal(cls, v: tuple[float, float, float, float] | None
               ) -> tuple[float, float, float, float] | None:
        if v is not None and min(v[0], v[1]) <= 0:
            raise ValueError("fx and fy must be positive")
        return v

    @model_validator(mode="after")
    def _posed(self) -> CameraSpecEntry:
        """A fixed camera needs a place or an eye and a target; a wrist camera needs neither."""
        if self.kind == "fixed":
            if self.place is None and (self.eye is None or self.target is None):
                raise ValueError("a fixed camera needs place (person or overhead), or eye and "
                                 "target")
            if self.place is not None and (self.eye is not None or self.target is not None):
                raise ValueError("a fixed camera has place or eye and target, not both")
        elif self.place is not None or self.eye is not None or self.target is not None:
            raise ValueError("a wrist camera moves with the hand: it takes offset, not place, "
                             "eye or target")
        return self


DEFAULT_CAMERAS: tuple[CameraSpecEntry, ...] = (
    # The person's camera sees the sides of stacks, where a coarse frame's rows cut the
    # blocks' edges: at 320 x 240 the twins scene's stacking failed in closed loop.
    CameraSpecEntry(name="person", place="person", resolution=(480, 360)),
    CameraSpecEntry(name="overhead", place="overhead"),
    CameraSpecEntry(name="wrist", kind="wrist"),
)
"""The set-up of a scene that declares no cameras: the person's side (480 x 360), overhead
(320 x 240), and the wrist (320 x 240)."""


class SceneSpec(_Model):
    """A whole workspace: the robot, the person, surfaces, zones, objects and cameras."""

    name: str = "scene"
    robot: str = "panda"
    user: UserSpec = UserSpec()
    surfaces: list[SurfaceSpec] = Field(min_length=1)
    zones: list[ZoneSpec] = []
    objects: list[ObjectSpec] = []
    mocap: dict[str, str] = {}
    """Motion-capture topics (geometry_msgs/TransformStamped) by object name, for a robot
    reached over ROS; an object not listed is on /vicon/<name>/<name> (spaces as _)."""

    @field_validator("mocap")
    @classmethod
    def _mocap_topics(cls, v: dict[str, str]) -> dict[str, str]:
        for name, topic in v.items():
            if not topic.startswith("/"):
                raise ValueError(f"the topic for {name!r} must start with / (got {topic!r})")
        return v

    @model_validator(mode="after")
    def _mocap_objects(self) -> SceneSpec:
        known = {o.name for o in self.objects}
        unknown = sorted(set(self.mocap) - known)
        if unknown:
            raise ValueError(f"mocap names objects the scene does not have: {unknown}")
        return self
    cameras: list[CameraSpecEntry] = []
    """The RGB-D cameras; none declared: DEFAULT_CAMERAS."""

    @field_validator("cameras")
    @classmethod
    def _unique_cameras(cls, v: list[CameraSpecEntry]) -> list[CameraSpecEntry]:
        names = [c.name for c in v]
        for n in names:
            if names.count(n) > 1:
                raise ValueError(f"camera name {n!r} is used twice")
        if sum(c.kind == "wrist" for c in v) > 1:
            raise ValueError("a robot has one wrist camera")
        if v and not any(c.kind == "fixed" for c in v):
            raise ValueError("at least one camera must be fixed (the wrist one only looks closely)")
        return v

    @property
    def camera_set(self) -> tuple[CameraSpecEntry, ...]:
        """The cameras declared, or the default set-up when none are."""
        return tuple(self.cameras) or DEFAULT_CAMERAS


class SceneError(ValueError):
    """A scene file that cannot be used; names the file, the entry and the field."""

    def __init__(self, message: str, *, file: str = "", entry: str = "", field: str = ""):
        self.file, self.entry, self.field, self.reason = file, entry, field, message
        parts = [p for p in (file, entry, field) if p]
        super().__init__(": ".join([*parts, message]))


def _entry_label(raw: Any, loc: tuple[Any, ...]) -> tuple[str, str]:
    """Split a pydantic error location into ("objects[2] 'green block'", "color")."""
    entry, field, node = "", "", raw
    i = 0
    while i < len(loc):
        key = loc[i]
        if isinstance(key, str) and i + 1 < len(loc) and isinstance(loc[i + 1], int):
            idx = loc[i + 1]
            items = node.get(key, []) if isinstance(node, dict) else []
            item = items[idx] if isinstance(items, list) and idx < len(items) else {}
            if not isinstance(item, dict) and entry:  # a number in a field ("at", 1): the field
                field = ".".join(str(k) for k in loc[i:])
                break
            node = item
            name = node.get("name") if isinstance(node, dict) else None
            entry = f"{entry}." if entry else ""
            entry += f"{key}[{idx}]" + (f" {name!r}" if name else "")
            i += 2
            continue
        field = ".".join(str(k) for k in loc[i:])
        break
    return entry, field


def checked_layout(spec: SceneSpec, file: str = "<scene>") -> Layout:
    """The cross-entry checks of a parsed scene against its robot (from `marcer.robots`);
    returns the scene's layout, or raises SceneError naming the entry and field."""
    from marcer import robots
    from marcer.scene.checks import RobotFit, check_scene  # they need the layout, thus spec

    try:
        model = robots.get(spec.robot)
    except KeyError as exc:
        raise SceneError(str(exc.args[0]), file=file, field="robot") from None
    except robots.RobotProfileError as exc:
        raise SceneError(str(exc), file=file, field="robot") from None
    return check_scene(spec, RobotFit(model.reach_m, model.gripper_opening_m), file=file)


def parse_scene(raw: Any, file: str = "<scene>") -> SceneSpec:
    """Validate a parsed YAML mapping into a SceneSpec (models and cross-checks)."""
    if not isinstance(raw, dict):
        raise SceneError("a scene must be a mapping with surfaces and objects", file=file)
    try:
        spec = SceneSpec.model_validate(raw)
    except ValidationError as exc:
        err = exc.errors()[0]
        entry, field = _entry_label(raw, tuple(err["loc"]))
        msg = str(err["msg"]).removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown field"
        raise SceneError(msg, file=file, entry=entry, field=field) from None
    checked_layout(spec, file=file)
    return spec


def load_scene(path: str | Path) -> SceneSpec:
    """Read, parse and validate a scene YAML file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise SceneError(f"cannot read: {exc.strerror}", file=str(path)) from None
    try:
        raw = load_yaml(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark else ""
        raise SceneError(f"not valid YAML: {getattr(exc, 'problem', exc)}", file=str(path),
                         entry=where) from None
    if isinstance(raw, dict) and isinstance(raw.get("robot"), str):
        from marcer import robots

        # A profile path is read relative to the scene file (else the robots folder).
        raw["robot"] = str(robots.profile_path(raw["robot"], near=path.parent.resolve())) \
            if raw["robot"].endswith((".yaml", ".yml")) else raw["robot"]
    return parse_scene(raw, file=str(path))


def with_robot(spec: SceneSpec, robot: str | None, file: str = "<scene>") -> SceneSpec:
    """The same scene on another robot (a profile key or path; None keeps the scene's),
    checked again: reach and gripper opening differ between robots."""
    if robot is None or robot == spec.robot:
        return spec
    other = spec.model_copy(update={"robot": robot})
    checked_layout(other, file=file)
    return other
