"""A prompt as plain data (image + chat messages), independent of any model library.

Every adapter (local transformers, OpenAI-compatible server, replay) consumes the same
:class:`Prompt`; an image part in a message refers to ``Prompt.image``.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass

import numpy as np

ASKS = ("box", "trace", "both")
ROLES = ("system", "user", "assistant")


@dataclass(frozen=True)
class ContentPart:
    """One part of a message: ``type`` is "image" (the prompt's image) or "text"."""

    type: str
    text: str = ""

    def __post_init__(self):
        if self.type not in ("image", "text"):
            raise ValueError(f"content part type must be 'image' or 'text', got {self.type!r}")
        if self.type == "image" and self.text:
            raise ValueError("an image part carries no text")

    def to_dict(self) -> dict:
        return {"type": "image"} if self.type == "image" else {"type": "text", "text": self.text}


@dataclass(frozen=True)
class Message:
    """A chat turn: ``role`` and a tuple of content parts."""

    role: str
    content: tuple

    def __post_init__(self):
        if self.role not in ROLES:
            raise ValueError(f"role must be one of {ROLES}, got {self.role!r}")
        object.__setattr__(self, "content", tuple(self.content))
        if not all(isinstance(p, ContentPart) for p in self.content):
            raise TypeError("Message.content must hold ContentPart objects")

    @property
    def text(self) -> str:
        return "".join(p.text for p in self.content if p.type == "text")

    def to_dict(self) -> dict:
        return {"role": self.role, "content": [p.to_dict() for p in self.content]}


def update_image_hash(h, image: np.ndarray) -> None:
    """Feeds an image (its shape, then its bytes) into the hashlib object `h`."""
    a = np.ascontiguousarray(image)
    h.update(repr(a.shape).encode("ascii"))
    h.update(a.tobytes())


def image_hash(image: np.ndarray) -> str:
    """sha256 of an image's shape and bytes: the one identity of an image (caches, sweeps, replays)."""
    h = hashlib.sha256()
    update_image_hash(h, image)
    return h.hexdigest()


def user_message(text: str, *, with_image: bool = True) -> Message:
    """The usual VLM user turn: the image first, then the text."""
    parts = (ContentPart("image"),) if with_image else ()
    return Message("user", parts + (ContentPart("text", text),))


@dataclass(frozen=True, eq=False)
class Prompt:
    """Image (H, W, 3 uint8) + messages + what is asked, in which coordinate convention.

    ``generation_suffix`` is text appended after the chat template's assistant header (RoboBrain
    2.0 appends "<think>"); a completion is parsed as ``generation_suffix + completion``.
    """

    image: np.ndarray
    messages: tuple
    asks: str
    convention: str
    preset: str
    generation_suffix: str = ""

    def __post_init__(self):
        img = np.asarray(self.image)
        if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
            raise ValueError(f"image must be an (H, W, 3) uint8 array, got {img.shape} {img.dtype}")
        if self.asks not in ASKS:
            raise ValueError(f"asks must be one of {ASKS}, got {self.asks!r}")
        img = np.array(img, copy=True, order="C")  # own copy: freezing it must not touch the caller's
        img.setflags(write=False)
        object.__setattr__(self, "image", img)
        object.__setattr__(self, "messages", tuple(self.messages))

    @property
    def image_size(self) -> tuple[int, int]:
        """(W, H) of the image in pixels."""
        return int(self.image.shape[1]), int(self.image.shape[0])

    @property
    def text(self) -> str:
        """The text of all messages joined by newlines (for logs)."""
        return "\n".join(m.text for m in self.messages)

    def to_dicts(self) -> list:
        """Messages as HF/OpenAI-style dicts; image parts are ``{"type": "image"}`` placeholders."""
        return [m.to_dict() for m in self.messages]

    def text_hash(self) -> str:
        """sha256 over the messages (roles, part types, texts) and the generation suffix."""
        blob = json.dumps([self.to_dicts(), self.generation_suffix], sort_keys=True, ensure_ascii=False)
        return hashlib.sha256(blob.encode("utf-8")).hexdigest()

    def prompt_hash(self) -> str:
        """sha256 over :meth:`text_hash` + image shape + image bytes (a cache key for answers)."""
        h = hashlib.sha256(self.text_hash().encode("ascii"))
        update_image_hash(h, self.image)
        return h.hexdigest()
