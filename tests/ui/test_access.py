"""The browser interface beyond loopback asks for a token: the check itself on hand-built
requests, then the demo's server bound to 0.0.0.0 (reached through 127.0.0.1, which is the
same listening socket) over plain HTTP, a websocket client and headless chromium."""

from __future__ import annotations

import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import viser
from websockets.datastructures import Headers
from websockets.exceptions import InvalidStatus
from websockets.http11 import Request
from websockets.sync.client import connect
from websockets.typing import Subprotocol

from marcer.scene.spec import load_scene
from marcer.ui.access import TOKEN_ENV, Guard, Refusal, check, is_loopback, resolve_token
from marcer.ui.harness import BackgroundDemo, launch_chromium
from tests.conftest import SCENES

TOKEN = "s3cret-token"
COOKIE = "marcer-token-8080"
SUBPROTOCOL = Subprotocol(f"viser-v{viser.__version__}")
QUERY = "where is the red block"
REPLY = "The red block is on the table."


def request(path: str = "/", **headers: str) -> Request:
    return Request(path, Headers({"Host": "robot:8080", **headers}))


@pytest.mark.parametrize(("host", "loopback"), [
    ("127.0.0.1", True), ("127.0.0.2", True), ("::1", True), ("localhost", True),
    ("0.0.0.0", False), ("::", False), ("192.168.1.20", False), ("robot.lab", False)])
def test_only_loopback_addresses_go_without_a_token(host: str, loopback: bool) -> None:
    assert is_loopback(host) is loopback


def test_token_comes_from_the_caller_then_the_environment_then_chance(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(TOKEN_ENV, "from-env")
    assert resolve_token("given") == "given"
    assert resolve_token() == "from-env"
    monkeypatch.delenv(TOKEN_ENV)
    first, second = resolve_token(), resolve_token()
    assert first != second and len(first) >= 40


@pytest.mark.parametrize(("req", "refusal"), [
    (request("/"), Refusal.NO_TOKEN),
    (request("/?token=guess"), Refusal.WRONG_TOKEN),
    (request("/", Cookie=f"{COOKIE}=guess"), Refusal.WRONG_TOKEN),
    (request("/", Cookie=f"marcer-token-9090={TOKEN}"), Refusal.NO_TOKEN),
    (request("/", Cookie='bad"cookie'), Refusal.NO_TOKEN),
    (request(f"/?token={TOKEN}"), None),
    (request("/", Cookie=f"other=1; {COOKIE}={TOKEN}"), None),
    (request("/", Cookie=f"{COOKIE}={TOKEN}", Upgrade="websocket",
             Origin="http://robot:8080"), None),
    (request("/", Cookie=f"{COOKIE}={TOKEN}", Upgrade="websocket",
             Origin="http://evil.example"), Refusal.FOREIGN_ORIGIN),
])
def test_check(req: Request, refusal: Refusal | None) -> None:
    assert check(req, TOKEN, COOKIE) == refusal


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> Iterator[BackgroundDemo]:
    spec = load_scene(SCENES / "blocks.yaml")
    with BackgroundDemo(spec, tmp_path_factory.mktemp("ui-data"), speed=3.0,
                        host="0.0.0.0") as d:
        yield d


def guard_of(demo: BackgroundDemo) -> Guard:
    assert demo.ui is not None and demo.ui.guard is not None
    return demo.ui.guard


def get(url: str, **headers: str) -> tuple[int, Any, bytes]:
    try:
        with urllib.request.urlopen(urllib.request.Request(url, headers=headers),
                                    timeout=30) as reply:
            return reply.status, reply.headers, reply.read()
    except urllib.error.HTTPError as exc:
        return exc.code, exc.headers, exc.read()


def test_viser_itself_listens_on_loopback_only(demo: BackgroundDemo) -> None:
    assert demo.ui is not None
    assert demo.ui.server.get_host() == "127.0.0.1"
    assert demo.ui.server.get_port() != demo.port
    assert guard_of(demo).port == demo.port == demo.ui.port
    url = demo.ui.url_to_open()
    assert url.endswith(f":{demo.port}/?token={guard_of(demo).token}")


def test_the_page_needs_the_token(demo: BackgroundDemo) -> None:
    token = guard_of(demo).token
    status, _, body = get(demo.url)
    assert status == 403 and b"token" in body
    assert get(f"{demo.url}/?token=not-{token}")[0] == 403
    status, headers, body = get(f"{demo.url}/?token={token}")
    assert status == 200 and b"<html" in body.lower()
    assert f"{guard_of(demo).cookie_name}={token}" in headers["Set-Cookie"]
    assert "HttpOnly" in headers["Set-Cookie"]
    # The cookie alone will do (the page's later loads); viser's 404s pass through.
    cookie = f"{guard_of(demo).cookie_name}={token}"
    assert get(demo.url, Cookie=cookie)[0] == 200
    assert get(f"{demo.url}/no-such-file.js", Cookie=cookie)[0] == 404


def test_the_websocket_needs_the_token(demo: BackgroundDemo) -> None:
    ws_url = demo.url.replace("http://", "ws://")
    token = guard_of(demo).token
    for refused in (ws_url, f"{ws_url}/?token=guess"):
        with pytest.raises(InvalidStatus) as info:
            connect(refused, subprotocols=[SUBPROTOCOL], open_timeout=10)
        assert info.value.response.status_code == 403
    assert guard_of(demo).refused[-1].websocket
    assert guard_of(demo).refused[-1].kind is Refusal.WRONG_TOKEN
    with connect(f"{ws_url}/?token={token}", subprotocols=[SUBPROTOCOL],
                 max_size=None, open_timeout=10) as ws:
        assert ws.subprotocol == SUBPROTOCOL
        assert isinstance(ws.recv(timeout=30), bytes)  # viser's scene, relayed
    # The browser test shows the other way: a typed command reaches the System.


@pytest.mark.slow
@pytest.mark.skipif(not Path("/usr/bin/chromium").exists(),
                    reason="Debian chromium is not installed")
def test_a_browser_without_the_token_is_refused_and_with_it_talks(
        demo: BackgroundDemo) -> None:
    playwright_api = pytest.importorskip("playwright.sync_api")
    with playwright_api.sync_playwright() as pw:
        browser = launch_chromium(pw)
        try:
            page = browser.new_page()
            page.set_default_timeout(90_000)
            assert page.goto(demo.url).status == 403
            assert page.goto(f"{demo.url}/?token={guard_of(demo).token}").status == 200
            page.locator("xpath=//label[normalize-space()='Command']"
                         "/ancestor::div[.//input][1]//input").fill(QUERY)
            page.get_by_role("button", name="Send", exact=True).click()
            page.get_by_text(REPLY).first.wait_for()
        finally:
            browser.close()
    assert demo.call(lambda s: s.replies[-1]) == REPLY
