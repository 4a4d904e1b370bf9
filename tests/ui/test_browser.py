"""The browser interface end to end: headless Debian chromium against the demo's server.

One server and one page for the module (software WebGL is slow); the tests run in order.
Set MARCER_UI_SCREENSHOT=path to save a screenshot of the page while the robot stacks.
"""

from __future__ import annotations

import io
import os
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from marcer.scene.spec import load_scene
from marcer.system import System
from tests.conftest import SCENES

playwright_api = pytest.importorskip("playwright.sync_api")
pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not Path("/usr/bin/chromium").exists(),
                                 reason="Debian chromium is not installed")]

from marcer.ui.harness import BackgroundDemo, launch_chromium  # noqa: E402
from marcer.ui.panels import set_camera  # noqa: E402
from marcer.ui.scene_view import GIZMO_SCALE_M  # noqa: E402

SCREENSHOT = os.environ.get("MARCER_UI_SCREENSHOT")
SPEED = 1.0 if SCREENSHOT else 3.0
"""Simulated seconds per wall second: fast, and still leaves the browser a core."""
LOAD_S = 90.0
RULE = "when the yellow block is in zone 1, wave"
YELLOW_XY = (0.45, -0.20)
EMPTY_XY = (0.60, -0.05)
"""Over the table, clear of every block (the zone is 12 cm square)."""
VIEWPORT = (1280, 800)
DRAG_CAMERA = ((0.45, -0.7, 1.3), (0.5, -0.1, 0.0))
"""Eye and target of the camera the gizmo is dragged under (m, world frame)."""
Vec3 = tuple[float, float, float]


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> Iterator[BackgroundDemo]:
    spec = load_scene(SCENES / "blocks.yaml")
    with BackgroundDemo(spec, tmp_path_factory.mktemp("ui-data"), speed=SPEED) as d:
        yield d


@pytest.fixture(scope="module")
def page(demo: BackgroundDemo) -> Iterator[Any]:
    with playwright_api.sync_playwright() as pw:
        browser = launch_chromium(pw)
        pg = browser.new_page(viewport={"width": VIEWPORT[0], "height": VIEWPORT[1]})
        pg.set_default_timeout(LOAD_S * 1000)
        pg.goto(demo.url)
        pg.get_by_role("button", name="Send", exact=True).wait_for()
        yield pg
        browser.close()


def wait_for(demo: BackgroundDemo, cond: Callable[[System], bool], timeout_s: float,
             what: str) -> None:
    """Poll a condition on the loop's thread until it holds."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if demo.call(cond):
            return
        time.sleep(0.3)
    state = demo.call(lambda s: (s.graph.snapshot()["zones"], [
        (r.name, r.enabled, r.fire_count) for r in s.rules.rules()], s.replies[-3:]))
    raise AssertionError(f"timed out waiting for {what}: {state}")


def field(page: Any, label: str) -> Any:
    """The inputs of a viser GUI row (its label is not linked to them)."""
    return page.locator(f"xpath=//label[normalize-space()='{label}']"
                        "/ancestor::div[.//input][1]//input")


def click(page: Any, name: str) -> None:
    page.get_by_role("button", name=name, exact=True).click()


def type_command(page: Any, text: str) -> None:
    field(page, "Command").fill(text)
    click(page, "Send")


def move_zone(demo: BackgroundDemo, page: Any, xy: tuple[float, float]) -> None:
    """Type a zone centre and apply it (the gizmo's drag calls the same zone edit)."""
    center = field(page, "Center (m)")
    ui = demo.ui
    assert ui is not None
    for _ in range(4):
        for i, v in enumerate(xy):
            center.nth(i).fill(f"{v:g}")
            center.nth(i).press("Tab")
        # viser may handle the browser's messages out of order: see both values arrive first.
        end = time.monotonic() + 8.0
        while time.monotonic() < end and tuple(ui.zones.center.value) != xy:
            time.sleep(0.2)
        if tuple(ui.zones.center.value) == xy:
            break
        print("typed centre not seen:", ui.zones.center.value,
              [center.nth(i).input_value() for i in range(2)])
    click(page, "Move / resize")
    wait_for(demo, lambda s: s.graph.zones["zone 1"].center == xy, 30, "the zone to move")


def project(eye: Vec3, target: Vec3, fov_rad: float, size: tuple[int, int],
            point: np.ndarray) -> tuple[float, float]:
    """Pixel of a world point for a z-up camera at eye looking at target."""
    e, t = np.asarray(eye), np.asarray(target)
    f = (t - e) / np.linalg.norm(t - e)
    r = np.cross(f, [0.0, 0.0, 1.0])
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    d = point - e
    w, h = size
    tan = np.tan(fov_rad / 2)
    x, y = (d @ r) / ((d @ f) * tan * w / h), (d @ u) / ((d @ f) * tan)
    return (float((x + 1) / 2 * w), float((1 - y) / 2 * h))


def drag_zone(demo: BackgroundDemo, page: Any, xy: tuple[float, float]) -> None:
    """Drag zone 1's gizmo with the mouse, one axis arrow at a time, to about xy."""
    ui = demo.ui
    assert ui is not None
    client = next(iter(ui.server.get_clients().values()))
    set_camera(client, *DRAG_CAMERA)
    time.sleep(3.0)
    fov = client.camera.fov
    for axis in (0, 1):
        zone = demo.call(lambda s: s.graph.zones["zone 1"])
        grab = np.array([*zone.center, zone.bottom + 0.005])
        grab[axis] += 0.6 * GIZMO_SCALE_M  # the middle of the axis arrow
        goal = grab.copy()
        goal[axis] += xy[axis] - zone.center[axis]
        (x0, y0), (x1, y1) = (project(*DRAG_CAMERA, fov, VIEWPORT, p) for p in (grab, goal))
        page.mouse.move(x0, y0)
        page.mouse.down()
        for k in range(1, 11):
            page.mouse.move(x0 + (x1 - x0) * k / 10, y0 + (y1 - y0) * k / 10)
            page.wait_for_timeout(80)
        page.mouse.up()
        page.wait_for_timeout(1000)
    wait_for(demo, lambda s: np.allclose(s.graph.zones["zone 1"].center, xy, atol=0.02), 30,
             "the dragged zone to arrive")


def fired(system: System) -> int:
    rules = system.rules.rules()
    return rules[0].fire_count if rules else -1


def screenshot(page: Any) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(page.screenshot())).convert("RGB")).astype(int)


def test_page_shows_the_robot(demo: BackgroundDemo, page: Any) -> None:
    """The robot's pixels appear where the person view puts it (top middle of the canvas)."""
    time.sleep(3.0)
    shown = screenshot(page)
    demo.call(lambda s: demo.ui.scene.set_robot_visible(False))  # type: ignore[union-attr]
    time.sleep(3.0)
    hidden = screenshot(page)
    demo.call(lambda s: demo.ui.scene.set_robot_visible(True))  # type: ignore[union-attr]
    changed = np.abs(shown - hidden).sum(axis=2) > 40
    h, w = changed.shape
    region = changed[: h // 2, w // 3: 2 * w // 3]
    elsewhere = changed[:, : w // 4]
    assert region.mean() > 0.02, f"only {region.mean():.3%} robot pixels in the region"
    assert elsewhere.mean() < 0.01


def test_zone_rule_approve_reject_disable_delete(demo: BackgroundDemo, page: Any) -> None:
    """Create a zone; reject then approve a zone rule; drag the zone over the yellow block
    with the gizmo: the rule fires; disable it: moving the zone away and back does not fire
    it; delete the zone: it leaves the scene graph and the zone file."""
    click(page, "New zone")
    wait_for(demo, lambda s: "zone 1" in s.graph.zones, 30, "zone 1 to exist")
    move_zone(demo, page, EMPTY_XY)

    type_command(page, RULE)
    wait_for(demo, lambda s: s.approval.pending is not None, 30, "a rule draft")
    click(page, "Reject")
    wait_for(demo, lambda s: s.approval.pending is None, 30, "the draft to be dropped")
    assert demo.call(lambda s: len(s.rules.rules())) == 0

    type_command(page, RULE)
    wait_for(demo, lambda s: s.approval.pending is not None, 30, "a second rule draft")
    click(page, "Approve")
    wait_for(demo, lambda s: len(s.rules.rules()) == 1, 30, "the approved rule")
    page.get_by_text("1. wave").wait_for()
    assert demo.call(fired) == 0

    drag_zone(demo, page, YELLOW_XY)
    wait_for(demo, lambda s: fired(s) >= 1, 60, "the zone rule to fire")
    wait_for(demo, lambda s: not s.dispatcher.busy, 90, "the wave to end")

    count = demo.call(fired)
    click(page, "Disable")
    wait_for(demo, lambda s: not s.rules.rules()[0].enabled, 30, "the rule to be disabled")
    move_zone(demo, page, EMPTY_XY)
    move_zone(demo, page, YELLOW_XY)
    time.sleep(12.0 / SPEED)
    assert demo.call(fired) == count
    assert not demo.call(lambda s: s.dispatcher.busy)

    click(page, "Delete zone")
    wait_for(demo, lambda s: "zone 1" not in s.graph.zones, 30, "the zone to be deleted")
    snap = demo.call(lambda s: s.graph.snapshot())
    assert all(z["name"] != "zone 1" for z in snap["zones"])
    assert not demo.call(lambda s: s.graph.g.has_node("zone 1"))
    saved = (demo.settings.data_dir / "zones.json").read_text()
    assert "zone 1" not in saved


def test_typed_command_stacks_red_on_blue(demo: BackgroundDemo, page: Any) -> None:
    """Blue starts on red: the planner unstacks blue, then puts red on it."""
    assert demo.call(lambda s: s.relations().on("blue block", "red block"))
    type_command(page, "stack the red block on the blue block")
    wait_for(demo, lambda s: s.dispatcher.busy, 30, "the robot to start")
    if SCREENSHOT:
        ui = demo.ui
        assert ui is not None
        from marcer.ui.scene_view import camera_presets

        set_camera(next(iter(ui.server.get_clients().values())),
                   *camera_presets(demo.system)["person view"])  # type: ignore[arg-type]
        close = page.locator(".mantine-Notification-closeButton")
        if close.count():
            close.first.click()
        wait_for(demo, lambda s: s.graph.held() is not None, 120, "the first pick")
        page.screenshot(path=SCREENSHOT)
    wait_for(demo, lambda s: not s.dispatcher.busy, 240, "the stack to finish")
    assert demo.call(lambda s: s.outcome.error) is None
    assert demo.call(lambda s: s.relations().on("red block", "blue block"))
    page.get_by_text("State: IDLE").wait_for()
