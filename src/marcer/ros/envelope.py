"""Versioned JSON payloads for std_msgs/String topics and the JSON services (no ROS needed).

Every payload is {"schema": "marcer/<kind>", "version": N, "data": {...}}: a receiver checks
both before reading data, so a message from an older or foreign sender is dropped, not guessed.
"""

from __future__ import annotations

import json
from typing import Any

SCHEMA_VERSION = 1
MAX_PAYLOAD_BYTES = 4_000_000
"""Larger payloads are refused before parsing (a scene graph of 64 objects is ~60 kB)."""


class WireError(ValueError):
    """A payload that is not valid JSON, names another schema or version, or lacks data."""


def schema(kind: str) -> str:
    """The schema name of a payload kind ("goal" → "marcer/goal")."""
    return f"marcer/{kind}"


def encode(kind: str, data: dict[str, Any]) -> str:
    """Wrap data as a payload of the given kind at the current schema version."""
    return json.dumps({"schema": schema(kind), "version": SCHEMA_VERSION, "data": data},
                      separators=(",", ":"))


def decode(text: str, kind: str) -> dict[str, Any]:
    """Unwrap a payload of the given kind; WireError says what is wrong with it."""
    if len(text) > MAX_PAYLOAD_BYTES:
        raise WireError(f"payload of {len(text)} bytes is over the {MAX_PAYLOAD_BYTES} limit")
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise WireError(f"not JSON ({exc.msg} at character {exc.pos})") from None
    if not isinstance(doc, dict):
        raise WireError(f"expected a JSON object, got {type(doc).__name__}")
    if doc.get("schema") != schema(kind):
        raise WireError(f"schema is {doc.get('schema')!r}, expected {schema(kind)!r}")
    version = doc.get("version")
    if version != SCHEMA_VERSION:
        raise WireError(f"schema version {version!r} is not supported "
                        f"(this node speaks version {SCHEMA_VERSION})")
    data = doc.get("data")
    if not isinstance(data, dict):
        raise WireError("the payload has no 'data' object")
    return data
