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

    def wait_for_subscribers(self, what: str, timeout_s: float | None = None) -> bool:
        """Block until someone listens (ROS 1 drops messages sent before that)."""
        return wait_until(lambda: self.pub.get_num_connections() > 0,
                          f"a subscriber to {self.pub.resolved_name} ({what})", timeout_s)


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


def wait_until(ready: Callable[[], bool], what: str, timeout_s: float | None = None,
               every_s: float = 5.0) -> bool:
    """Wait for a peer with a clear log line now and every few seconds; False on timeout."""
    if ready():
        return True
    rospy.loginfo("waiting for %s ...", what)
    start = last = time.monotonic()
    while not rospy.is_shutdown():
        if ready():
            rospy.loginfo("found %s after %.1f s", what, time.monotonic() - start)
            return True
        now = time.monotonic()
        if timeout_s is not None and now - start > timeout_s:
            rospy.logwarn("gave up waiting for %s after %.0f s", what, timeout_s)
            return False
        if now - last >= every_s:
            rospy.loginfo("still waiting for %s (%.0f s)", what, now - start)
            last = now
        time.sleep(0.05)
    return False


def wait_for_service(name: str, peer: str, timeout_s: float | None = None) -> bool:
    """Wait for a service of a peer node, logging while it is missing."""
    def ready() -> bool:
        try:
            rospy.wait_for_service(name, timeout=0.05)
            return True
        except rospy.ROSException:
            return False
    return wait_until(ready, f"service {name} (the {peer} node)", timeout_s)
