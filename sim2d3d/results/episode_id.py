"""`EpisodeId`: which seeded instance of which scene an episode is (written `scene/seed`)."""

from __future__ import annotations

from typing import NamedTuple


class EpisodeId(NamedTuple):
    """An episode's identity: scene name and seed. `str(EpisodeId("wipe_table", 3)) == "wipe_table/3"`."""

    scene: str
    seed: int

    def __str__(self) -> str:
        return f"{self.scene}/{int(self.seed)}"

    @classmethod
    def parse(cls, text: "str | EpisodeId") -> "EpisodeId":
        """Reads `scene/seed`; the error says what was expected."""
        if isinstance(text, EpisodeId):
            return text
        scene, sep, seed = str(text).rpartition("/")
        if not sep or not scene or not seed.isdigit():
            raise ValueError(f"episode id {text!r} is not 'scene/seed' (seed a non-negative integer)")
        return cls(scene, int(seed))
