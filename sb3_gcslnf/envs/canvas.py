"""A tiny numpy raster for ``render_mode="rgb_array"`` (no display, no extra dependency)."""

from __future__ import annotations

import numpy as np

WHITE = (255, 255, 255)
GREY = (110, 110, 110)
RED = (220, 30, 30)
GREEN = (20, 170, 60)
BLUE = (40, 90, 220)


class Canvas:
    """An RGB image that maps world coordinates ``[low, high]^2`` to pixels (y points up)."""

    def __init__(self, low: float, high: float, size: int = 256):
        self.low, self.high, self.size = float(low), float(high), size
        self.image = np.full((size, size, 3), 255, dtype=np.uint8)
        ys, xs = np.mgrid[0:size, 0:size]
        scale = (self.high - self.low) / size
        self._world_x = self.low + (xs + 0.5) * scale
        self._world_y = self.high - (ys + 0.5) * scale

    def fill(self, mask: np.ndarray, color: tuple[int, int, int]) -> None:
        self.image[mask] = color

    def disc(self, center, radius: float, color) -> None:
        self.fill((self._world_x - center[0]) ** 2 + (self._world_y - center[1]) ** 2 <= radius**2, color)

    def rect(self, x0: float, y0: float, x1: float, y1: float, color) -> None:
        self.fill((self._world_x >= x0) & (self._world_x <= x1) & (self._world_y >= y0) & (self._world_y <= y1), color)

    def star(self, center, radius: float, color) -> None:
        """A five-pointed star, the paper's goal marker."""
        dx, dy = self._world_x - center[0], self._world_y - center[1]
        r = np.hypot(dx, dy)
        angle = np.arctan2(dy, dx) - np.pi / 2
        spikes = 0.5 + 0.5 * np.abs(np.cos(2.5 * angle))
        self.fill(r <= radius * (0.45 + 0.55 * spikes**4), color)

    def segment(self, start, end, width: float, color) -> None:
        start, end = np.asarray(start, float), np.asarray(end, float)
        direction = end - start
        length_sq = max(float(direction @ direction), 1e-12)
        px, py = self._world_x - start[0], self._world_y - start[1]
        along = np.clip((px * direction[0] + py * direction[1]) / length_sq, 0.0, 1.0)
        self.fill(np.hypot(px - along * direction[0], py - along * direction[1]) <= width / 2, color)
