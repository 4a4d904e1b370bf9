"""A real roscore on a free port and MARCER's nodes as separate processes, for ROS tests."""

from __future__ import annotations

import signal
import subprocess
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from marcer.ros import names
from marcer.ros.launch import CORE_NODES, ClientProcess, RosLauncher, wait_until

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "examples" / "scenes" / "blocks.yaml"


class RosGraph:
    """One master, the node processes started on it (a RosLauncher), and a client."""

    def __init__(self, tmp: Path, host: str = "127.0.0.1", port: int | None = None):
        self.tmp, self.host = tmp, host
        self.launch = RosLauncher(tmp, host=host, port=port, scene=SCENE, cwd=ROOT,
                                  env={"MARCER_DATA_DIR": str(tmp / "data")})
        self.port = self.launch.port
        self.env = self.launch.env
        self.procs = self.launch.procs
        self.client: ClientProcess | None = None

    # -- processes ----------------------------------------------------------------------
    def spawn(self, name: str, argv: list[str], env: dict[str, str] | None = None,
              prefix: list[str] | None = None) -> subprocess.Popen[bytes]:
        """Start a process in its own session, output to tmp/<name>.log."""
        return self.launch.spawn(name, argv, env=env, prefix=prefix)

    def start_master(self) -> None:
        """roscore on our port; wait until it answers."""
        try:
            self.launch.start_master(timeout_s=30)
        except (TimeoutError, RuntimeError) as exc:
            pytest.fail(str(exc))

    def node(self, node: str, *args: str, env: dict[str, str] | None = None,
             prefix: list[str] | None = None) -> subprocess.Popen[bytes]:
        """Start `marcer ros NODE ...` as its own process."""
        return self.launch.node(node, *args, env=env, prefix=prefix)

    def kill(self, name: str, sig: int = signal.SIGKILL) -> None:
        """Kill a process and its children."""
        self.launch.kill(name, sig)

    def log(self, name: str) -> str:
        """Everything a process printed so far."""
        return self.launch.log(name)

    def close(self) -> None:
        """Stop the client, the nodes, then the master."""
        if self.client is not None:
            self.client.close()
        self.launch.stop(sig=signal.SIGKILL)

    # -- talking ------------------------------------------------------------------------
    def _ask(self, cmd: dict[str, Any]) -> dict[str, Any]:
        if self.client is None:
            self.client = self.launch.client("tests.ros.rosclient", "test_client")
        return self.client.ask(cmd, timeout_s=float(cmd.get("timeout_s", 30.0)) + 30.0)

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
        try:
            return wait_until(ok, timeout_s, what, every_s)
        except TimeoutError as exc:
            pytest.fail(str(exc))

    def settled_support(self, obj: str, want: str, timeout_s: float) -> None:
        """Wait until obj rests on want and everything is still, in physics."""
        def done() -> bool:
            t = self.truth()
            return bool(t["objects"][obj]["support"] == want and t["speed_m_s"] < 0.01
                        and t["holding"] is None)
        self.wait(done, timeout_s, f"{obj} to rest on {want} in the sim", every_s=1.0)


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
