"""Two hosts: the speech node in its own network namespace reaches the master on the other.

A veth pair joins the test's namespace (the robot computer, 10.203.N.1, master and every
other node) to a new one (the person's laptop, 10.203.N.2, only the speech node); each side
sets ROS_IP to its own address, as on two real machines.
"""

from __future__ import annotations

import os
import subprocess
from collections.abc import Iterator

import pytest

from tests.ros.conftest import RosGraph, start_core

pytestmark = pytest.mark.slow


def _ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, text=True)


@pytest.fixture(scope="module")
def laptop() -> Iterator[tuple[str, str, str]]:
    """A network namespace with its own address; yields (namespace, its ip, our ip)."""
    if os.geteuid() != 0:
        pytest.fail("the two-host check needs root for `ip netns` (CI runs as root)")
    n = os.getpid() % 200 + 20
    ns, ours, theirs = f"marcer-laptop-{n}", f"mv{n}a", f"mv{n}b"
    host_ip, laptop_ip = f"10.203.{n}.1", f"10.203.{n}.2"
    _ip("netns", "add", ns)
    try:
        _ip("link", "add", ours, "type", "veth", "peer", "name", theirs)
        _ip("link", "set", theirs, "netns", ns)
        _ip("addr", "add", f"{host_ip}/24", "dev", ours)
        _ip("link", "set", ours, "up")
        _ip("netns", "exec", ns, "ip", "addr", "add", f"{laptop_ip}/24", "dev", theirs)
        _ip("netns", "exec", ns, "ip", "link", "set", theirs, "up")
        _ip("netns", "exec", ns, "ip", "link", "set", "lo", "up")
        yield ns, laptop_ip, host_ip
    finally:
        subprocess.run(["ip", "link", "del", ours], capture_output=True)
        subprocess.run(["ip", "netns", "del", ns], capture_output=True)


def test_speech_from_another_host_stacks_the_blocks(
        laptop: tuple[str, str, str], tmp_path_factory: pytest.TempPathFactory) -> None:
    """The same text-command test, with speech on the laptop side of the veth pair."""
    ns, laptop_ip, host_ip = laptop
    graph = RosGraph(tmp_path_factory.mktemp("two_hosts"), host=host_ip)
    try:
        start_core(graph)
        assert graph.support("red block") == "table"
        env = {**graph.env, "ROS_IP": laptop_ip}
        graph.node("speech", "--text", "stack the red block on the blue block", env=env,
                   prefix=["ip", "netns", "exec", ns])
        graph.wait(lambda: "robot: Okay." in graph.log("speech"), 60,
                   "the reply to reach the laptop")
        assert laptop_ip in graph.node_uri("/marcer_speech")
        graph.settled_support("red block", "blue block", timeout_s=150)
        assert "heard 'stack the red block on the blue block'" in graph.log("rule_generator")
    finally:
        graph.close()
