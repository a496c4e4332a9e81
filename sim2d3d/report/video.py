"""Episode video: frames grabbed during execution, written as H.264 MP4 (imageio-ffmpeg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


class VideoRecorder:
    """Collects RGB frames at `fps` of simulated time and writes them to an MP4 file."""

    def __init__(self, fps: int = 25):
        if fps <= 0:
            raise ValueError(f"fps must be positive, got {fps}")
        self.fps = fps
        self.frames: list[np.ndarray] = []
        self._next_t = 0.0

    def due(self, sim_time: float) -> bool:
        """True when a frame should be grabbed at this simulated time."""
        if sim_time + 1e-9 >= self._next_t:
            self._next_t += 1.0 / self.fps
            return True
        return False

    def add(self, rgb: np.ndarray) -> None:
        self.frames.append(np.ascontiguousarray(rgb))

    def write(self, path: str | Path) -> Path:
        """Writes the frames; returns the path."""
        import imageio.v2 as imageio

        path = Path(path)
        with imageio.get_writer(path, fps=self.fps, codec="libx264", quality=7, macro_block_size=8) as w:
            for f in self.frames:
                w.append_data(f)
        return path
