"""The Donkey Simulator protocol's pieces that both sides share: framing JSON messages, the
camera frame's encoding and the scene names. Numpy, Pillow and the standard library only."""

from __future__ import annotations

import base64
import io
import json
import re
from typing import Any

import numpy as np
from numpy.typing import NDArray

DEFAULT_PORT = 9091
"""gym-donkeycar's default port."""
DEFAULT_SCENES = ("loop", "plain", "loop-2000000", "2000000")
"""The rooms served when none is named: gym-donkeycar's four registered levels (0-3) load these."""
PROTOCOL_VERSION = "2"
MAX_MESSAGE_BYTES = 1 << 20
"""A client's unparsed bytes beyond this are dropped (logged): no message is this long."""
_SCENE = re.compile(r"^(loop|plain|loop-\d+|\d+)$")


def check_scene(name: str) -> str:
    """``name`` if it names a room this server can build, else a ValueError naming the forms."""
    if not _SCENE.match(name):
        raise ValueError(
            f"sim-server: scene {name!r} is not a room; expected 'loop', 'plain', 'loop-N' "
            "(loop room N of a split) or 'N' (road-network room N of a split, e.g. 2000001)"
        )
    return name


class MessageReader:
    """Splits a byte stream into JSON objects, with or without separators between them.

    An object whose braces balance but whose JSON is bad, or text between objects, is reported
    (``errors``) and skipped; unparsed bytes beyond :data:`MAX_MESSAGE_BYTES` are dropped."""

    def __init__(self) -> None:
        self._buffer = ""
        self.errors: list[str] = []

    def feed(self, data: bytes) -> list[dict[str, Any]]:
        self._buffer += data.decode("utf-8", errors="replace")
        messages: list[dict[str, Any]] = []
        while True:
            start = self._buffer.find("{")
            self._skip(start if start >= 0 else len(self._buffer))
            end = _object_end(self._buffer) if start >= 0 else None
            if end is None:
                break  # the rest has not arrived yet
            text, self._buffer = self._buffer[:end], self._buffer[end:]
            try:
                messages.append(json.loads(text))
            except json.JSONDecodeError as error:
                self.errors.append(f"malformed JSON ({error.msg}): {text[:80]!r}")
        if len(self._buffer) > MAX_MESSAGE_BYTES:
            self.errors.append(
                f"dropped {len(self._buffer)} unparsed bytes (no message is that long)"
            )
            self._buffer = ""
        return messages

    def _skip(self, n: int) -> None:
        junk = self._buffer[:n].strip()
        if junk:
            self.errors.append(f"not JSON, skipped: {junk[:80]!r}")
        self._buffer = self._buffer[n:]


def _object_end(text: str) -> int | None:
    """The index just past the JSON object that ``text`` starts with (its braces balanced
    outside strings), or None while it is incomplete."""
    depth, in_string, escaped = 0, False, False
    for i, char in enumerate(text):
        if in_string:
            if escaped:
                escaped = False
            elif char == "\\":
                escaped = True
            elif char == '"':
                in_string = False
        elif char == '"':
            in_string = True
        elif char == "{":
            depth += 1
        elif char == "}":
            depth -= 1
            if depth == 0:
                return i + 1
    return None


def encode_image(frame: NDArray[np.uint8]) -> str:
    """An RGB frame as base64 PNG (lossless, so a hash of the decoded frame is the frame's)."""
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(frame).save(buffer, format="PNG", compress_level=1)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def decode_image(text: str) -> NDArray[np.uint8]:
    """A telemetry ``image`` (base64 PNG or JPEG) as an RGB array."""
    from PIL import Image

    with Image.open(io.BytesIO(base64.b64decode(text))) as image:
        return np.asarray(image.convert("RGB"))


def error_message(text: str) -> dict[str, Any]:
    return {"msg_type": "error", "error": text}
