"""rospy plumbing for versioned JSON: String publishers and subscribers, and JSON services.

Services use one type, marcer_msgs/JsonCall (request `string json`, response `string json`),
built at run time with genpy so no catkin workspace is needed. A malformed message or request
is logged and dropped; the sender of a request gets {"ok": false, "error": ...} back.
"""

from __future__ import annotations

import threading
import time
import traceback
from collections.abc import Callable
from functools import cache
from typing import Any

from marcer.ros.env import rospy, std_msgs
from marcer.ros.envelope import WireError, decode, encode

Handler = Callable[[dict[str, Any]], dict[str, Any] | None]

SRV_TEXT = "string json\n---\nstring json\n"


class CallError(RuntimeError):
    """A JSON service answered with an error, or could not be reached in time."""


@cache
def json_call_type() -> Any:
    """The marcer_msgs/JsonCall service class (built once per process)."""
    import genmsg
    import genmsg.gentools
    import genmsg.msg_loader
    import genpy.dynamic

    ctx = genmsg.MsgContext.create_default()
    spec = genmsg.msg_loader.load_srv_from_string(ctx, SRV_TEXT, "marcer_msgs/JsonCall")
    classes = {}
    for part in ("Request", "Response"):
        name = f"marcer_msgs/JsonCall{part}"
        classes[part] = genpy.dynamic.generate_dynamic(name, "string json\n")[name]
    return type("JsonCall", (), {"_type": "marcer_msgs/JsonCall",
                                 "_md5sum": genmsg.gentools.compute_md5(ctx, spec),
                                 "_request_class": classes["Request"],
                                 "_response_class": classes["Response"]})


class JsonPublisher:
    """Publishes dicts of one payload kind as std_msgs/String."""

    def __init__(self, topic: str, kind: str, latch: bool = False, queue_size: int = 10):
        self.kind = kind
        self.pub = rospy.Publisher(topic, std_msgs.String, queue_size=queue_size, latch=latch)

    def publish(self, data: dict[str, Any]) -> None:
        """Send one payload."""
        self.pub.publish(std_msgs.String(data=encode(self.kind, data)))

    def subscribed(self) -> bool:
        """Whether anyone listens yet (ROS 1 drops what is sent before that)."""
        return bool(self.pub.get_num_connections() > 0)


def subscribe(topic: str, kind: str, callback: Callable[[dict[str, Any]], object],
              queue_size: int = 50) -> Any:
    """Deliver each valid payload of a kind; malformed ones are logged and dropped."""
    def deliver(msg: Any) -> None:
        try:
            data = decode(msg.data, kind)
        except WireError as exc:
            rospy.logwarn("dropped a malformed message on %s: %s", topic, exc)
            return
        try:
            callback(data)
        except (KeyError, TypeError, ValueError) as exc:
            rospy.logwarn("dropped a message on %s that does not fit schema marcer/%s: %s: %s",
                          topic, kind, type(exc).__name__, exc)
    return rospy.Subscriber(topic, std_msgs.String, deliver, queue_size=queue_size)


def serve(name: str, kind: str, handler: Handler) -> Any:
    """Offer a JSON service; the handler's ValueError/KeyError become an error reply."""
    srv = json_call_type()
    reply_kind = f"{kind}/reply"

    def handle(req: Any) -> Any:
        try:
            data = decode(req.json, kind)
        except WireError as exc:
            rospy.logwarn("refused a malformed request to %s: %s", name, exc)
            return srv._response_class(json=encode(reply_kind, {"ok": False, "error": str(exc)}))
        try:
            out = {"ok": True, "data": handler(data) or {}}
        except (KeyError, TypeError, ValueError) as exc:
            rospy.logwarn("request to %s failed: %s", name, _message(exc))
            out = {"ok": False, "error": _message(exc)}
        except Exception as exc:  # a bug must not take the node down; the log says where
            rospy.logerr("request to %s crashed: %s\n%s", name, exc, traceback.format_exc())
            out = {"ok": False, "error": f"internal error: {exc}"}
        return srv._response_class(json=encode(reply_kind, out))
    return rospy.Service(name, srv, handle)


def _message(exc: BaseException) -> str:
    return str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)


_proxies: dict[str, Any] = {}
_proxies_lock = threading.Lock()


def call(name: str, kind: str, data: dict[str, Any], timeout_s: float = 10.0) -> dict[str, Any]:
    """Call a JSON service and return its data; CallError if it fails or is not there."""
    with _proxies_lock:
        proxy = _proxies.get(name)
        if proxy is None:
            proxy = _proxies[name] = rospy.ServiceProxy(name, json_call_type())
    try:
        proxy.wait_for_service(timeout=timeout_s)
        resp = proxy(json=encode(kind, data))
    except rospy.ROSException as exc:
        raise CallError(f"{name} is not available: {exc}") from None
    except rospy.ServiceException as exc:
        raise CallError(f"{name} failed: {exc}") from None
    try:
        out = decode(resp.json, f"{kind}/reply")
    except WireError as exc:
        raise CallError(f"{name} sent a malformed reply: {exc}") from None
    if not out.get("ok"):
        raise CallError(f"{name}: {out.get('error', 'unknown error')}")
    data_out = out.get("data")
    return data_out if isinstance(data_out, dict) else {}


class Awaited:
    """A peer a part waits for without blocking its loop.

    Calling it checks once; it logs when the wait starts, every few seconds while it lasts,
    and when the peer is found.
    """

    def __init__(self, what: str, check: Callable[[], bool], every_s: float = 5.0):
        self.what, self.check, self.every_s = what, check, every_s
        self._since: float | None = None
        self._said = 0.0
        self.found = False

    def lost(self) -> None:
        """The peer went away: wait (and log) again."""
        if self.found:
            rospy.logwarn("lost %s; waiting for it again", self.what)
        self.found, self._since = False, None

    def __call__(self) -> bool:
        if self.found:
            return True
        now = time.monotonic()
        if self.check():
            self.found = True
            if self._since is not None:
                rospy.loginfo("found %s after %.1f s", self.what, now - self._since)
            return True
        if self._since is None:
            self._since = self._said = now
            rospy.loginfo("waiting for %s ...", self.what)
        elif now - self._said >= self.every_s:
            self._said = now
            rospy.loginfo("still waiting for %s (%.0f s)", self.what, now - self._since)
        return False


def service_up(name: str) -> bool:
    """Whether a service answers now (checks for at most 50 ms)."""
    try:
        rospy.wait_for_service(name, timeout=0.05)
        return True
    except rospy.ROSException:
        return False
