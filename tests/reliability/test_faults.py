"""Fault injection: each fault gives the person one clear sentence and the system keeps going.

Every test injects a real fault (a killed planner process, a real time limit, an arm that
cannot get there, a camera that stops, a microphone that vanishes, a server that hangs)
and then checks that the next command still works, in physics where it acts.
"""

from __future__ import annotations

import os
import signal
import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from marcer.errors import ErrorCode, sentence
from marcer.language.intents import RuleDraftIntent
from marcer.language.interpreter import Interpreter
from marcer.language.llm import LlmBackend, LlmConfig
from marcer.perception import PerceptionMode
from marcer.planning.goals import parse_goal
from marcer.scene.detection import Detection
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene, parse_scene
from marcer.system import CAMERA_BACK, CAMERA_STOPPED, System
from tests.conftest import SCENES


@pytest.fixture
def blocks() -> Iterator[System]:
    system = System(load_scene(SCENES / "blocks.yaml"))
    yield system
    system.close()


def _achieve_ok(system: System, goal: str, a: str, b: str) -> None:
    """The next command works: the goal is planned, executed and true in physics."""
    system.achieve(parse_goal(goal))
    assert system.run_until_idle(300.0)
    assert system.outcome.error is None, system.outcome.reply
    assert system.relations().on(a, b)


def _fd_children() -> list[int]:
    """Fast Downward driver processes started by this test process."""
    out = []
    for pid in (int(d) for d in os.listdir("/proc") if d.isdigit()):
        try:
            stat = Path(f"/proc/{pid}/stat").read_text()
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes()
        except OSError:
            continue
        ppid = int(stat.rsplit(")", 1)[1].split()[1])
        if ppid == os.getpid() and b"fast-downward.py" in cmd:
            out.append(pid)
    return out


# -- (a) the task planner ------------------------------------------------------------------
def test_planner_killed_mid_plan_is_said_and_the_next_goal_runs(blocks: System) -> None:
    blocks.dispatcher.ports.engine = "fd-lama"
    killed: list[int] = []

    def kill_the_planner() -> None:
        end = time.monotonic() + 30.0
        while not killed and time.monotonic() < end:
            for pid in _fd_children():
                os.killpg(pid, signal.SIGKILL)  # the real process group, as an OOM kill would
                killed.append(pid)
            time.sleep(0.002)

    killer = threading.Thread(target=kill_the_planner)
    killer.start()
    before = blocks.world.state()
    blocks.achieve(parse_goal("on(red block, blue block)"))
    assert blocks.run_until_idle(60.0)
    killer.join()
    assert killed
    assert blocks.outcome.error is ErrorCode.PLANNER_FAILED
    assert blocks.outcome.reply == ("My task planner was stopped before it finished, so I did "
                                    "not move. Please ask again.")
    after = blocks.world.state()
    for name, obj in before.objects.items():
        assert np.allclose(obj.position, after.objects[name].position, atol=0.002)
    assert _fd_children() == []
    _achieve_ok(blocks, "on(red block, blue block)", "red block", "blue block")


def test_planner_time_limit_is_said_and_the_next_goal_runs(blocks: System) -> None:
    ports = blocks.dispatcher.ports
    ports.engine, ports.plan_timeout_s = "fd-lama", 0.05  # less than Python takes to start
    blocks.achieve(parse_goal("on(red block, blue block)"))
    assert blocks.run_until_idle(60.0)
    assert blocks.outcome.error is ErrorCode.PLANNER_FAILED
    assert "ran out of time" in blocks.outcome.reply
    assert blocks.action_log == [] and _fd_children() == []
    ports.plan_timeout_s = 60.0
    _achieve_ok(blocks, "on(red block, blue block)", "red block", "blue block")


# -- (b, c) motion: no collision-free path, no IK ------------------------------------------
def _reach_scene() -> System:
    """A reachable block, one behind a wall, and one beyond the arm's reach."""
    spec = parse_scene({"name": "reach", "surfaces": [
        {"name": "table", "kind": "table", "center": [0.45, 0.35], "size": [0.4, 0.3]},
        {"name": "far table", "kind": "table", "center": [0.78, 0.0], "size": [0.2, 0.5]},
        {"name": "wall", "kind": "shelf", "center": [0.55, 0.0], "size": [0.16, 1.2],
         "levels": [{"name": "wall top", "top": 1.0}]},
        {"name": "distant table", "kind": "table", "center": [0.3, -1.3], "size": [0.3, 0.3]}],
        "objects": [
            {"name": "green block", "kind": "block", "color": "green", "size": 0.05,
             "on": "table", "at": [0.4, 0.35]},
            {"name": "red block", "kind": "block", "color": "red", "size": 0.05,
             "on": "far table", "at": [0.76, 0.0]},
            {"name": "blue block", "kind": "block", "color": "blue", "size": 0.05,
             "on": "table", "at": [0.5, 0.35]}]})
    system = System(spec)
    system.move_object("blue block", "distant table")  # a person carries it out of reach
    system.advance(0.5)
    return system


@pytest.mark.parametrize("target", ["red block", "blue block"])
def test_motion_failure_is_said_and_the_next_pick_runs(target: str) -> None:
    system = _reach_scene()
    try:
        from marcer.actions import Action

        system.do([Action("pick", target)])
        assert system.run_until_idle(60.0)
        assert system.outcome.error in (ErrorCode.UNREACHABLE, ErrorCode.MOTION_PLANNING_FAILED)
        assert system.outcome.reply == sentence(system.outcome.error, target)
        assert system.action_log == []
        system.do([Action("pick", "green block")])
        assert system.run_until_idle(60.0)
        assert system.outcome.error is None, system.outcome.reply
        assert system.motion.holding() == "green block"
    finally:
        system.close()


# -- (d) the camera stops ------------------------------------------------------------------
class StoppableCamera(PerceptionMode):
    """The real perception mode behind a device boundary that can stop delivering frames."""

    name = "stoppable"

    def __init__(self, inner: PerceptionMode):
        super().__init__(inner.rate_hz)
        self.inner, self.stopped = inner, False

    def detect(self) -> list[Detection]:
        """The inner mode's frame, or the read time-out of a camera that stopped."""
        if self.stopped:
            raise TimeoutError("no frame from the camera")
        return self.inner.detect()


def test_camera_stop_marks_the_belief_stale_once_and_recovers(blocks: System) -> None:
    camera = StoppableCamera(blocks.perception)
    blocks.perception = camera
    blocks.advance(0.5)
    assert not blocks.graph.stale
    camera.stopped = True
    blocks.move_object("red block", (0.45, 0.2))  # the world changes while nobody looks
    blocks.advance(3.0)
    assert blocks.graph.stale
    assert blocks.replies.count(CAMERA_STOPPED) == 1
    assert blocks.graph.object("red block").position[:2] != pytest.approx((0.45, 0.2), abs=0.02)
    camera.stopped = False
    blocks.advance(0.5)
    assert not blocks.graph.stale and blocks.replies.count(CAMERA_BACK) == 1
    assert blocks.graph.object("red block").position[:2] == pytest.approx((0.45, 0.2), abs=0.02)
    _achieve_ok(blocks, "on(red block, blue block)", "red block", "blue block")


# -- (e) the microphone is removed while listening -----------------------------------------
def test_microphone_removed_mid_stream_is_said_and_it_listens_again(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # Injected at the sounddevice boundary (no sound card here): its stream raises the
    # PortAudioError that PortAudio gives when the device goes away (paDeviceUnavailable).
    import sounddevice as sd

    from marcer.speech.audio import Microphone, NoAudioDevice

    state = {"alive": 2}

    class Stream:
        def __init__(self, **kw: object) -> None:
            self.n = int(kw["blocksize"])  # type: ignore[call-overload]

        def __enter__(self) -> Stream:
            return self

        def __exit__(self, *exc: object) -> None:
            return None

        def read(self, n: int) -> tuple[np.ndarray, bool]:
            if state["alive"] <= 0:
                raise sd.PortAudioError("Device unavailable", -9985)
            state["alive"] -= 1
            return np.ones((n, 1), dtype=np.int16), False

    monkeypatch.setattr(sd, "InputStream", Stream)
    monkeypatch.setattr(sd, "check_input_settings", lambda **kw: None)
    mic = Microphone(max_s=1.0)
    got = []
    with pytest.raises(NoAudioDevice) as err:
        for chunk in mic.chunks():
            got.append(chunk)
    assert len(got) == 2
    assert err.value.failure.code is ErrorCode.NO_AUDIO_DEVICE
    assert err.value.failure.sentence.startswith("There is no microphone: the microphone stopped")
    state["alive"] = 100  # plugged back in: the next listen works
    assert len(Microphone(max_s=0.3).read_all()) == int(0.3 * 16000)


# -- (f) the language model's server hangs -------------------------------------------------
@pytest.fixture
def hung_server() -> Iterator[str]:
    """A real HTTP server on 127.0.0.1 that accepts connections and never answers."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(16)
    conns: list[socket.socket] = []
    stop = threading.Event()

    def accept() -> None:
        sock.settimeout(0.05)
        while not stop.is_set():
            try:
                conns.append(sock.accept()[0])
            except OSError:
                continue

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{sock.getsockname()[1]}/v1"
    stop.set()
    thread.join()
    for c in conns:
        c.close()
    sock.close()


RULE = "when the cheezit is in zone 1, move it to the top shelf"


def test_hung_llm_server_times_out_falls_back_and_says_so_once(hung_server: str) -> None:
    graph = SceneGraph(load_scene(SCENES / "kitchen.yaml"))
    gen = LlmBackend(LlmConfig(hung_server, samples=2, timeout_s=0.3, retries=1))
    it = Interpreter(graph, rule_parser=gen)
    t0 = time.monotonic()
    first = it.interpret(RULE).intent
    assert time.monotonic() - t0 < 5.0  # two time-outs, not a hang
    assert isinstance(first, RuleDraftIntent) and first.trigger["where"] == "zone 1"
    assert first.note == sentence(ErrorCode.LLM_UNAVAILABLE, "the built-in grammar")
    assert gen.client.failed_calls == 2 and gen.last_error
    t0 = time.monotonic()
    second = it.interpret(RULE.replace("top", "bottom")).intent
    assert time.monotonic() - t0 < 0.25  # the hung server is left alone for a while
    assert isinstance(second, RuleDraftIntent) and second.note == ""
    assert gen.client.failed_calls == 2
    assert it.interpret("put the cheezit on the top shelf").to_json()["intent"]["type"] == "goal"
