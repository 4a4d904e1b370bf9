"""Start a roscore and MARCER's nodes as separate processes, and stop them again.

A small, typed stand-in for roslaunch (no catkin workspace needed): the master runs on a
given or free port, every process in its own session (so a kill reaches its children),
output goes to one log file per process, and ROS_HOME lives in the log folder.

    with RosLauncher(Path("/tmp/marcer-ros"), scene=Path("examples/scenes/blocks.yaml")) as ros:
        ros.start_master()
        for node in CORE_NODES:
            ros.node(node)
        ...  # talk to the nodes (ros.env has ROS_MASTER_URI and ROS_IP)
"""

from __future__ import annotations

import contextlib
import json
import os
import queue
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from types import TracebackType
from typing import IO, Any, TypeVar

from marcer.ros.commands import NEEDS_SCENE

T = TypeVar("T")

CORE_NODES = ("rule_generator", "rule_monitor", "action_dispatcher", "scene_graph",
              "perception", "sim")
"""Every node but speech; nodes start in any order (each waits for its peers)."""
MASTER = "roscore"
"""The process name the master is kept under."""


def free_port(host: str = "127.0.0.1") -> int:
    """A TCP port nobody listens on now."""
    with socket.socket() as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


def port_open(host: str, port: int) -> bool:
    """Whether something accepts TCP connections there (checks for at most 0.2 s)."""
    with socket.socket() as s:
        s.settimeout(0.2)
        return s.connect_ex((host, port)) == 0


def wait_until(ok: Callable[[], T], timeout_s: float, what: str, every_s: float = 0.1) -> T:
    """Poll until ok() is truthy and return it; TimeoutError naming what was awaited."""
    end = time.monotonic() + timeout_s
    while True:
        got = ok()
        if got:
            return got
        if time.monotonic() > end:
            raise TimeoutError(f"timed out after {timeout_s:.0f} s waiting for {what}")
        time.sleep(every_s)


def marcer_command() -> list[str]:
    """How to run `marcer`: the script next to this Python, else the one on PATH."""
    script = Path(sys.executable).with_name("marcer")
    if script.exists():
        return [str(script)]
    found = shutil.which("marcer")
    if found is None:
        raise FileNotFoundError("no `marcer` command next to this Python or on PATH")
    return [found]


class RosLauncher:
    """One ROS master and the processes started on it, each in its own process group.

    Reads: the environment (plus `env` overrides). Writes: `<log_dir>/<name>.log` per
    process and ROS_HOME at `<log_dir>/ros_home`. Without a log_dir, a temporary folder.
    """

    def __init__(self, log_dir: Path | None = None, *, host: str = "127.0.0.1",
                 port: int | None = None, scene: Path | None = None,
                 env: Mapping[str, str] | None = None, cwd: Path | None = None):
        self.log_dir = log_dir or Path(tempfile.mkdtemp(prefix="marcer-ros-"))
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.host = host
        """The address every process advertises (ROS_IP) and the master listens on."""
        self.port = port or free_port(host)
        self.scene = scene
        """The scene file given to the nodes that read one (sim, perception, scene_graph)."""
        self.cwd = cwd
        self.env: dict[str, str] = {
            **os.environ, "ROS_MASTER_URI": self.master_uri, "ROS_IP": host,
            "ROS_HOME": str(self.log_dir / "ros_home"), "PYTHONUNBUFFERED": "1", **(env or {})}
        self.env.pop("ROS_HOSTNAME", None)  # it would win over ROS_IP
        self.procs: dict[str, subprocess.Popen[bytes]] = {}
        """Running processes by name, in start order."""

    @property
    def master_uri(self) -> str:
        """ROS_MASTER_URI for every process on this master."""
        return f"http://{self.host}:{self.port}"

    def log_path(self, name: str) -> Path:
        """Where a process's output goes."""
        return self.log_dir / f"{name}.log"

    def log(self, name: str) -> str:
        """Everything a process printed so far ("" before it started)."""
        path = self.log_path(name)
        return path.read_text(errors="replace") if path.exists() else ""

    # -- starting -------------------------------------------------------------------------
    def spawn(self, name: str, argv: list[str], env: Mapping[str, str] | None = None,
              prefix: list[str] | None = None) -> subprocess.Popen[bytes]:
        """Start a process in its own session, output appended to its log."""
        if name in self.procs:
            raise ValueError(f"a process named {name!r} is already running")
        with open(self.log_path(name), "ab") as out:
            proc = subprocess.Popen([*(prefix or []), *argv], env=dict(env or self.env),
                                    stdout=out, stderr=subprocess.STDOUT, cwd=self.cwd,
                                    start_new_session=True)
        self.procs[name] = proc
        return proc

    def start_master(self, timeout_s: float = 30.0) -> None:
        """`roscore -p PORT`; return once it accepts connections."""
        proc = self.spawn(MASTER, ["roscore", "-p", str(self.port)])

        def up() -> bool:
            if proc.poll() is not None:
                raise RuntimeError(f"roscore exited with {proc.returncode}:\n{self.log(MASTER)}")
            return port_open(self.host, self.port)
        wait_until(up, timeout_s, f"roscore to listen on {self.master_uri}")

    def node(self, node: str, *args: str, env: Mapping[str, str] | None = None,
             prefix: list[str] | None = None) -> subprocess.Popen[bytes]:
        """Start `marcer ros NODE [--scene FILE] ARGS...` under the name NODE."""
        scene: list[str] = []
        if node in NEEDS_SCENE:
            if self.scene is None:
                raise ValueError(f"the {node} node needs a scene file (RosLauncher(scene=...))")
            scene = ["--scene", str(self.scene)]
        return self.spawn(node, [*marcer_command(), "ros", node, *scene, *args], env=env,
                          prefix=prefix)

    # -- stopping -------------------------------------------------------------------------
    def kill(self, name: str, sig: int = signal.SIGKILL, timeout_s: float = 20.0) -> None:
        """Signal a process's group and wait for it; SIGKILL if it outlives timeout_s."""
        proc = self.procs.pop(name)
        _signal_group(proc, sig)
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            _signal_group(proc, signal.SIGKILL)
            proc.wait(timeout=timeout_s)

    def stop(self, sig: int = signal.SIGINT, grace_s: float = 5.0) -> None:
        """Stop every node (sig, then SIGKILL after grace_s), then the master the same way."""
        nodes = {n: p for n, p in self.procs.items() if n != MASTER}
        for proc in nodes.values():
            _signal_group(proc, sig)
        end = time.monotonic() + grace_s
        for name in nodes:
            self.kill(name, sig, timeout_s=max(0.1, end - time.monotonic()))
        if MASTER in self.procs:
            self.kill(MASTER, signal.SIGINT, timeout_s=grace_s)

    def client(self, module: str, name: str) -> ClientProcess:
        """Start a client process (`python -m module`, see marcer.ros.client) on this master."""
        return ClientProcess([sys.executable, "-m", module], self.env, self.log_path(name),
                             cwd=self.cwd)

    def __enter__(self) -> RosLauncher:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.stop()


class ClientProcess:
    """A client process (marcer.ros.client.serve): one JSON command, one JSON answer.

    Its stderr (rospy's log) goes to `log`; a client that does not answer in time or exits
    raises, naming the log.
    """

    def __init__(self, argv: list[str], env: Mapping[str, str], log: Path,
                 cwd: Path | None = None, ready_timeout_s: float = 60.0):
        with open(log, "ab") as err:
            self.proc = subprocess.Popen(argv, env=dict(env), text=True, cwd=cwd,
                                         stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                         stderr=err, start_new_session=True)
        self.log = log
        self._lines: queue.Queue[str] = queue.Queue()
        threading.Thread(target=self._read, args=(self.proc.stdout,), daemon=True).start()
        self._answer(ready_timeout_s)

    def _read(self, stream: IO[str]) -> None:
        for line in stream:
            self._lines.put(line)
        self._lines.put("")

    def _answer(self, timeout_s: float) -> dict[str, Any]:
        try:
            line = self._lines.get(timeout=timeout_s)
        except queue.Empty:
            raise TimeoutError(f"the ROS client did not answer in {timeout_s:.0f} s "
                               f"(log: {self.log})") from None
        if not line:
            raise RuntimeError(f"the ROS client exited (log: {self.log})")
        out: dict[str, Any] = json.loads(line)
        return out

    def ask(self, cmd: dict[str, Any], timeout_s: float = 60.0) -> dict[str, Any]:
        """Send one command; its answer, {"ok": ...} as the client wrote it."""
        assert self.proc.stdin is not None
        self.proc.stdin.write(json.dumps(cmd) + "\n")
        self.proc.stdin.flush()
        return self._answer(timeout_s)

    def close(self) -> None:
        """End the client (closing stdin ends its loop; kill if it lingers)."""
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def _signal_group(proc: subprocess.Popen[bytes], sig: int) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, sig)
