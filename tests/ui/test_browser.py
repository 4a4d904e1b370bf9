"""The browser interface end to end: headless Debian chromium against the demo's server.

One server and one page for the module (software WebGL is slow); the tests run in order.
The browser's fake microphone plays a command spoken with espeak-ng (push-to-talk tests).
Set MARCER_UI_SCREENSHOT=path to save a screenshot of the page while the robot stacks.
"""

from __future__ import annotations

import io
import os
import shutil
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from marcer.scene.spec import load_scene
from marcer.speech.audio import SAMPLE_RATE, read_wav, resample, write_wav
from marcer.speech.tts import synthesize
from marcer.system import System
from tests.conftest import SCENES

playwright_api = pytest.importorskip("playwright.sync_api")
pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not Path("/usr/bin/chromium").exists(),
                                 reason="Debian chromium is not installed")]

from marcer.ui.harness import BackgroundDemo, fake_microphone_args, launch_chromium  # noqa: E402
from marcer.ui.panels import set_camera  # noqa: E402
from marcer.ui.scene_view import CORNER_GIZMO_SCALE_M, GIZMO_SCALE_M  # noqa: E402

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
WAKE = "hey fetch"
SPOKEN = "stack the green block on the red block"
"""Said after the typed stack (red on blue): one pick and place onto the red block."""
WAKE_PAUSE_S = 0.2
"""Silence put between the two espeak clips (espeak already ends "hey fetch" with ~0.33 s of
silence): push-to-talk as people use it, with a short pause after the wake word."""
HOLD_S = 6.5
"""How long push-to-talk is held: the whole fake recording (about 5.4 s) and a margin."""


def spoken_command(folder: Path) -> Path:
    """ "hey fetch", a pause, the command, with silence around, as a 48 kHz WAV."""
    wake = read_wav(synthesize(WAKE, folder / "wake.wav"))
    command = read_wav(synthesize(SPOKEN, folder / "command.wav"))
    def quiet(s: float) -> np.ndarray:
        return np.zeros(int(s * SAMPLE_RATE), np.int16)
    # Leading silence: the first moments of capture may be lost while Web Audio starts.
    samples = np.concatenate([quiet(0.5), wake, quiet(WAKE_PAUSE_S), command, quiet(1.5)])
    return write_wav(folder / "microphone.wav", resample(samples, SAMPLE_RATE, 48000), 48000)


@pytest.fixture(scope="module")
def microphone_wav(tmp_path_factory: pytest.TempPathFactory) -> Path | None:
    if shutil.which("espeak-ng") is None:
        return None
    return spoken_command(tmp_path_factory.mktemp("microphone"))


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> Iterator[BackgroundDemo]:
    spec = load_scene(SCENES / "blocks.yaml")
    with BackgroundDemo(spec, tmp_path_factory.mktemp("ui-data"), speed=SPEED) as d:
        yield d


@pytest.fixture(scope="module")
def page(demo: BackgroundDemo, microphone_wav: Path | None) -> Iterator[Any]:
    with playwright_api.sync_playwright() as pw:
        browser = launch_chromium(pw, fake_microphone_args(microphone_wav)
                                  if microphone_wav else [])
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


def drag_along(page: Any, fov: float, grab: np.ndarray, goal: np.ndarray) -> None:
    """Drag with the mouse from one world point to another, under DRAG_CAMERA."""
    (x0, y0), (x1, y1) = (project(*DRAG_CAMERA, fov, VIEWPORT, p) for p in (grab, goal))
    page.mouse.move(x0, y0)
    page.mouse.down()
    for k in range(1, 11):
        page.mouse.move(x0 + (x1 - x0) * k / 10, y0 + (y1 - y0) * k / 10)
        page.wait_for_timeout(80)
    page.mouse.up()
    page.wait_for_timeout(1000)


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
        drag_along(page, fov, grab, goal)
    wait_for(demo, lambda s: np.allclose(s.graph.zones["zone 1"].center, xy, atol=0.02), 30,
             "the dragged zone to arrive")


def fired(system: System) -> int:
    rules = system.rules.rules()
    return rules[0].fire_count if rules else -1


def screenshot(page: Any) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(page.screenshot())).convert("RGB")).astype(int)


def settled_screenshot(page: Any, timeout_s: float = 60.0) -> np.ndarray:
    """A screenshot once two in a row, 0.5 s apart, agree: software WebGL under load can
    still be fading the scene in or drawing the last change when a fixed sleep ends."""
    last = screenshot(page)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        time.sleep(0.5)
        now = screenshot(page)
        if (np.abs(now - last).sum(axis=2) > 40).mean() < 0.001:
            return now
        last = now
    raise AssertionError(f"the page kept changing for {timeout_s:.0f} s")


def test_page_shows_the_robot(demo: BackgroundDemo, page: Any) -> None:
    """The robot's pixels appear where the person view puts it (top middle of the canvas)."""
    time.sleep(1.0)
    shown = settled_screenshot(page)
    demo.call(lambda s: demo.ui.scene.set_robot_visible(False))  # type: ignore[union-attr]
    time.sleep(1.0)
    hidden = settled_screenshot(page)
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


def hold_to_talk(page: Any, seconds: float) -> None:
    """Press the push-to-talk button with the mouse, hold it, let go."""
    button = page.locator("#marcer-ptt")
    button.scroll_into_view_if_needed()
    box = button.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    page.wait_for_timeout(int(seconds * 1000))
    page.mouse.up()


RELEASE_JS = """() => new Promise(done => { const t0 = Date.now(); const id = setInterval(() => {
    if (marcerPtt.state() === 'recording' && Date.now() - t0 >= 420) {
        clearInterval(id);
        document.getElementById('marcer-ptt').dispatchEvent(
            new PointerEvent('pointerup', {bubbles: true}));
        done(); } }, 5); })"""
"""Let go in the page itself, just past a tap (which would keep recording) and as soon as
recording runs: Playwright's round trips under load could let half a second of audio in."""


def short_press(page: Any) -> None:
    """Press push-to-talk for far too little audio for a command."""
    button = page.locator("#marcer-ptt")
    box = button.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()  # a real press: the page may start audio
    page.evaluate(RELEASE_JS)
    page.mouse.up()  # ignored: the page already let go


def ptt_note(page: Any) -> str:
    return str(page.locator("#marcer-ptt-note").text_content())


def test_push_to_talk_stacks_green_on_red(demo: BackgroundDemo, page: Any,
                                          microphone_wav: Path | None) -> None:
    """Hold to talk while the fake microphone says the command: it is heard, shown in the
    conversation and carried out."""
    if microphone_wav is None:
        pytest.skip("espeak-ng is not installed")
    assert not demo.call(lambda s: s.relations().on("green block", "red block"))
    page.locator("#marcer-ptt", has_text="Hold to talk").wait_for()
    hold_to_talk(page, HOLD_S)
    page.get_by_text(f"Heard: {SPOKEN}").wait_for()
    heard = demo.call(lambda s: s.speech.heard[-1])
    assert heard.chosen == SPOKEN, heard.to_json()
    assert "Sent" in ptt_note(page)
    # No wait for the start: under load the page may show "Heard" after the robot is done.
    wait_for(demo, lambda s: not s.dispatcher.busy and s.relations().on("green block",
                                                                         "red block"),
             240, "the stack to finish")
    assert demo.call(lambda s: s.outcome.error) is None


def test_push_to_talk_explains_denied_microphone_and_short_press(demo: BackgroundDemo,
                                                                  page: Any) -> None:
    """Permission denied and a press too short for a command each give a clear line under
    the button, and nothing reaches the robot."""
    heard = demo.call(lambda s: s.speech.recordings)
    page.evaluate("""() => { window._realGum = navigator.mediaDevices.getUserMedia;
        navigator.mediaDevices.getUserMedia = () =>
            Promise.reject(new DOMException('denied', 'NotAllowedError')); }""")
    try:
        hold_to_talk(page, 0.6)
        page.get_by_text("Microphone permission was denied").wait_for()
        page.evaluate("""() => { navigator.mediaDevices.getUserMedia = () =>
            Promise.reject(new DOMException('none', 'NotFoundError')); }""")
        hold_to_talk(page, 0.6)
        page.get_by_text("No microphone was found").wait_for()
    finally:
        page.evaluate("() => { navigator.mediaDevices.getUserMedia = window._realGum; }")
    short_press(page)
    page.wait_for_function("() => marcerPtt.state() === 'idle'")
    assert "Too short" in ptt_note(page), ptt_note(page)
    assert page.locator("#marcer-ptt").text_content() == "Hold to talk"
    time.sleep(2.0)
    assert demo.call(lambda s: s.speech.recordings) == heard


def test_corner_gizmo_resizes_a_zone(demo: BackgroundDemo, page: Any) -> None:
    """Drag the small gizmo at a zone's corner out along x, then y: the zone grows to match."""
    click(page, "New zone")
    name = "zone 1"  # the first free number: the zone test deleted its zone 1
    wait_for(demo, lambda s: name in s.graph.zones, 30, "a new zone")
    move_zone(demo, page, EMPTY_XY)
    ui = demo.ui
    assert ui is not None
    client = next(iter(ui.server.get_clients().values()))
    set_camera(client, *DRAG_CAMERA)
    time.sleep(3.0)
    want = [0.18, 0.16]
    for axis in (0, 1):
        zone = demo.call(lambda s: s.graph.zones[name])
        corner = np.array([zone.center[0] + zone.size[0] / 2, zone.center[1] + zone.size[1] / 2,
                           zone.bottom + 0.005])
        grab = corner.copy()
        grab[axis] += 0.6 * CORNER_GIZMO_SCALE_M  # the middle of the axis arrow
        goal = grab.copy()
        goal[axis] += (want[axis] - zone.size[axis]) / 2  # the centre stays: half the growth
        drag_along(page, client.camera.fov, grab, goal)
        wait_for(demo, lambda s, a=axis: abs(s.graph.zones[name].size[a] - want[a]) < 0.02,
                 30, f"the zone to resize along axis {axis}")
    zone = demo.call(lambda s: s.graph.zones[name])
    assert zone.center == EMPTY_XY and zone.size[2] == pytest.approx(0.20)
    click(page, "Delete zone")
    wait_for(demo, lambda s: name not in s.graph.zones, 30, "the zone to be deleted")
