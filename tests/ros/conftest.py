"""A real roscore on a free port and MARCER's nodes as separate processes, for ROS tests."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from marcer.ros import names

ROOT = Path(__file__).resolve().parents[2]
MARCER = str(Path(sys.executable).with_name("marcer"))
SCENE = str(ROOT / "examples" / "scenes" / "blocks.yaml")


def free_port() -> int:
    """A TCP port nobody listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class RosGraph:
    """One master, the node processes started on it, and a client to talk to them."""

    def __init__(self, tmp: Path, host: str = "127.0.0.1", port: int | None = None):
        self.tmp, self.host = tmp, host
        self.port = port or free_port()
        self.env = {**os.environ, "ROS_MASTER_URI": f"http://{host}:{self.port}",
                    "ROS_IP": host, "ROS_HOME": str(tmp / "ros_home"),
                    "MARCER_DATA_DIR": str(tmp / "data"), "PYTHONUNBUFFERED": "1"}
        self.env.pop("ROS_HOSTNAME", None)
        self.procs: dict[str, subprocess.Popen[bytes]] = {}
        self.client: subprocess.Popen[str] | None = None
        self._logs: dict[str, Path] = {}

    # -- processes ----------------------------------------------------------------------
    def spawn(self, name: str, argv: list[str], env: dict[str, str] | None = None,
              prefix: list[str] | None = None) -> subprocess.Popen[bytes]:
        """Start a process in its own session, output to tmp/<name>.log."""
        log = self.tmp / f"{name}.log"
        self._logs[name] = log
        with open(log, "ab") as out:
            proc = subprocess.Popen([*(prefix or []), *argv], env=env or self.env, stdout=out,
                                    stderr=subprocess.STDOUT, cwd=ROOT, start_new_session=True)
        self.procs[name] = proc
        return proc

    def start_master(self) -> None:
        """roscore on our port; wait until it answers."""
        self.spawn("roscore", ["roscore", "-p", str(self.port)])
        self.wait(lambda: _port_open(self.host, self.port), 30, "roscore to listen")

    def node(self, node: str, *args: str, env: dict[str, str] | None = None,
             prefix: list[str] | None = None) -> subprocess.Popen[bytes]:
        """Start `marcer ros NODE ...` as its own process."""
        scene = ["--scene", SCENE] if node in ("sim", "scene_graph", "perception", "all") else []
        return self.spawn(node, [MARCER, "ros", node, *scene, *args], env=env, prefix=prefix)

    def kill(self, name: str, sig: int = signal.SIGKILL) -> None:
        """Kill a process and its children."""
        proc = self.procs.pop(name)
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, sig)
        proc.wait(timeout=20)

    def log(self, name: str) -> str:
        """Everything a process printed so far."""
        return self._logs[name].read_text(errors="replace")

    def close(self) -> None:
        """Stop the client, the nodes, then the master."""
        if self.client is not None:
            self.client.stdin.close()  # type: ignore[union-attr]
            self.client.kill()
            self.client.wait()
        for name in [n for n in self.procs if n != "roscore"] + ["roscore"]:
            if name in self.procs:
                self.kill(name, signal.SIGINT if name == "roscore" else signal.SIGKILL)

    # -- talking ------------------------------------------------------------------------
    def _client(self) -> subprocess.Popen[str]:
        if self.client is None:
            self.client = subprocess.Popen(
                [sys.executable, str(Path(__file__).with_name("rosclient.py"))], env=self.env,
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, cwd=ROOT)
            assert json.loads(self.client.stdout.readline())["ready"]  # type: ignore[union-attr]
        return self.client

    def _ask(self, cmd: dict[str, Any]) -> dict[str, Any]:
        client = self._client()
        client.stdin.write(json.dumps(cmd) + "\n")  # type: ignore[union-attr]
        client.stdin.flush()  # type: ignore[union-attr]
        out: dict[str, Any] = json.loads(client.stdout.readline())  # type: ignore[union-attr]
        return out

    def call(self, service: str, data: dict[str, Any] | None = None,
             timeout_s: float = 30.0) -> dict[str, Any]:
        """Call a JSON service; fails the test on an error reply."""
        out = self._ask({"op": "call", "service": service, "kind": names.SERVICE_KINDS[service],
                         "data": data or {}, "timeout_s": timeout_s})
        assert out["ok"], out["error"]
        return dict(out["data"])

    def try_call(self, service: str, data: dict[str, Any] | None = None) -> dict[str, Any]:
        """Call a JSON service; returns {"ok": ..., "data" | "error": ...}."""
        return self._ask({"op": "call", "service": service, "kind": names.SERVICE_KINDS[service],
                          "data": data or {}, "timeout_s": 5.0})

    def publish_raw(self, topic: str, text: str) -> None:
        """Publish a std_msgs/String exactly as given, once someone listens."""
        out = self._ask({"op": "publish", "topic": topic, "text": text})
        assert out["ok"], out.get("error")

    def latest(self, topic: str) -> str:
        """The last String seen on a topic by the client ("" before any)."""
        return str(self._ask({"op": "latest", "topic": topic})["text"])

    def seen(self, topic: str) -> tuple[int, str]:
        """How many messages of what type the client has had on a topic (any type)."""
        out = self._ask({"op": "seen", "topic": topic})
        return int(out["count"]), str(out["type"])

    def node_uri(self, node: str) -> str:
        """The XML-RPC address a node registered with the master."""
        out = self._ask({"op": "node_uri", "node": node})
        assert out["ok"], out.get("error")
        return str(out["uri"])

    def truth(self) -> dict[str, Any]:
        """The sim's true relations now."""
        return self.call(names.SIM_TRUTH)

    def support(self, obj: str) -> str | None:
        """What an object rests on in physics now."""
        return self.truth()["objects"][obj]["support"]  # type: ignore[no-any-return]

    @staticmethod
    def wait(ok: Callable[[], object], timeout_s: float, what: str, every_s: float = 0.5) -> Any:
        """Poll until ok() is truthy; fail naming what was awaited."""
        end = time.monotonic() + timeout_s
        while True:
            got = ok()
            if got:
                return got
            if time.monotonic() > end:
                pytest.fail(f"timed out after {timeout_s:.0f} s waiting for {what}")
            time.sleep(every_s)

    def settled_support(self, obj: str, want: str, timeout_s: float) -> None:
        """Wait until obj rests on want and everything is still, in physics."""
        def done() -> bool:
            t = self.truth()
            return bool(t["objects"][obj]["support"] == want and t["speed_m_s"] < 0.01
                        and t["holding"] is None)
        self.wait(done, timeout_s, f"{obj} to rest on {want} in the sim", every_s=1.0)


def _port_open(host: str, port: int) -> bool:
    with socket.socket() as s:
        s.settimeout(0.2)
        return s.connect_ex((host, port)) == 0


CORE_NODES = ("rule_generator", "rule_monitor", "action_dispatcher", "scene_graph",
              "perception", "sim")
"""Started in this order, the reverse of the data flow: every node must wait for its peers."""


def start_core(graph: RosGraph) -> None:
    """The master and every node but speech, each its own process; wait for the sim."""
    graph.start_master()
    for node in CORE_NODES:
        graph.node(node)
        if node == "action_dispatcher":  # its peers come up only once it says it waits
            graph.wait(lambda: "waiting for" in graph.log("action_dispatcher"), 60,
                       "the dispatcher to wait for its peers")
    graph.wait(lambda: graph.try_call(names.SIM_TRUTH)["ok"], 90, "the sim node")


@pytest.fixture(scope="module")
def ros(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RosGraph]:
    """A master and every node but speech on the loopback interface."""
    graph = RosGraph(tmp_path_factory.mktemp("ros"))
    try:
        start_core(graph)
        yield graph
    finally:
        graph.close()
