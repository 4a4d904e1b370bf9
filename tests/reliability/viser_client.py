"""A minimal viser websocket client: what a browser sends when a person types and clicks.

It speaks viser's wire format (zstd-compressed msgpack frames from the server, msgpack
GuiUpdateMessages back), so a test can drive a real `marcer demo` process without a browser.
"""

from __future__ import annotations

import threading
import time
from typing import Any

import msgspec.msgpack
import viser
import zstandard
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect


class ViserClient:
    """One connection to a viser server; keeps every GUI element's props by uuid."""

    def __init__(self, port: int, timeout_s: float = 30.0):
        self._ws = connect(f"ws://127.0.0.1:{port}",
                           subprotocols=[f"viser-v{viser.__version__}"],  # type: ignore[list-item]
                           open_timeout=timeout_s, max_size=None)
        self._lock = threading.Lock()
        self.gui: dict[str, dict[str, Any]] = {}
        """uuid → the element's message fields (type, props, value), updates applied."""
        self._zstd = zstandard.ZstdDecompressor()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        # viser counts a client as connected (and runs its callbacks) after its first camera.
        self._ws.send(msgspec.msgpack.encode({
            "type": "ViewerCameraMessage", "wxyz": (1.0, 0.0, 0.0, 0.0),
            "position": (1.0, 0.0, 1.0), "fov": 1.0, "near": 0.01, "far": 100.0,
            "image_height": 480, "image_width": 640, "look_at": (0.0, 0.0, 0.0),
            "up_direction": (0.0, 0.0, 1.0)}))

    def _read(self) -> None:
        try:
            for raw in self._ws:
                assert isinstance(raw, bytes)
                size = int.from_bytes(raw[:8], "little")
                clen = int.from_bytes(raw[8:16], "little")
                inner = self._zstd.decompress(raw[16:16 + clen], max_output_size=size)
                for msg in msgspec.msgpack.decode(inner)["messages"]:
                    self._apply(msg)
        except ConnectionClosed:
            return

    def _apply(self, msg: dict[str, Any]) -> None:
        kind = msg.get("type", "")
        with self._lock:
            if kind == "GuiUpdateMessage" and msg["uuid"] in self.gui:
                el = self.gui[msg["uuid"]]
                for k, v in msg["updates"].items():
                    if k in el.get("props", {}):
                        el["props"][k] = v
                    else:
                        el[k] = v
            elif kind.startswith("Gui") and "uuid" in msg and "props" in msg:
                self.gui[msg["uuid"]] = msg

    def find(self, kind: str, label: str, timeout_s: float = 30.0) -> str:
        """The uuid of the GUI element of a type ("GuiButtonMessage") and label."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            with self._lock:
                for uuid, el in self.gui.items():
                    if el["type"] == kind and el["props"].get("label") == label:
                        return uuid
            time.sleep(0.05)
        raise TimeoutError(f"no {kind} labelled {label!r}")

    def markdown(self) -> list[str]:
        """The content of every markdown element, as the page shows it now."""
        with self._lock:
            return [str(el["props"].get("_markdown", "")) for el in self.gui.values()
                    if el["type"] == "GuiMarkdownMessage"]

    def send(self, uuid: str, value: object) -> None:
        """Set an input's value (a button: True is a click), as the browser does."""
        self._ws.send(msgspec.msgpack.encode(
            {"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}}))

    def say(self, text: str) -> None:
        """Type a command into the Command box and press Send."""
        self.send(self.find("GuiTextMessage", "Command"), text)
        time.sleep(0.1)  # the server applies the text before the click, in order
        self.send(self.find("GuiButtonMessage", "Send"), True)

    def close(self) -> None:
        """Close the connection."""
        self._ws.close()
        self._reader.join(5.0)
