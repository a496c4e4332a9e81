"""Prompts as data (image + messages) and the named presets (ours and the published ones)."""

from .base import ASKS, ContentPart, Message, Prompt, image_hash, update_image_hash, user_message
from .presets import PRESETS, Preset, get_preset

__all__ = ["ASKS", "ContentPart", "Message", "PRESETS", "Preset", "Prompt", "get_preset", "image_hash", "update_image_hash",
           "user_message"]
