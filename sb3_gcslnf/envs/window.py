"""A pygame window for ``render_mode="human"`` of the 2-D goal envs.

pygame (the window library of Gymnasium's classic-control envs) is imported only when a
human-mode env is built; it comes with the ``zoo`` extra (``pip install 'sb3-gcslnf[zoo]'``)
or ``pip install pygame``. Without a display, set ``SDL_VIDEODRIVER=dummy`` (as the tests do)
to draw into an invisible window.
"""

from __future__ import annotations

import os
from types import ModuleType
from typing import Any

import numpy as np


def import_pygame() -> ModuleType:
    """The pygame module; an ImportError that says how to install it when it is missing."""
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")  # no banner on import
    try:
        import pygame
    except ImportError as error:
        raise ImportError(
            "render_mode='human' needs pygame: pip install pygame (or the zoo extra, pip install 'sb3-gcslnf[zoo]')"
        ) from error
    return pygame


class Window:
    """Shows RGB frames in a pygame window, at most ``fps`` frames a second.

    The window opens with the first frame, at that frame's size, and opens again after :meth:`close`.
    pygame has one window per process: the windows of several envs share it (the latest frame shows)
    and closing one closes it for all (the others open it again with their next frame).

    :param title: the window caption.
    :param fps: the frame rate :meth:`show` keeps to.
    """

    def __init__(self, title: str, fps: float):
        self._pygame = import_pygame()
        self.title, self.fps = title, fps
        self._clock: Any = None  # set while this window is open

    @property
    def screen(self) -> Any:
        """The pygame surface of the window while it is open, else None."""
        return self._pygame.display.get_surface() if self._clock is not None else None

    def show(self, frame: np.ndarray) -> None:
        """Draw ``frame`` (an (H, W, 3) uint8 array), then wait until its time slot at ``fps`` has passed."""
        height, width = frame.shape[:2]
        screen = self.screen
        if screen is None or screen.get_size() != (width, height):
            screen = self._open(width, height)
        self._pygame.surfarray.blit_array(screen, frame.swapaxes(0, 1))  # pygame indexes pixels (x, y)
        self.process_events()
        self._pygame.display.flip()
        self._clock.tick(self.fps)

    def process_events(self) -> None:
        """Let the window system handle pending events (moves, redraws), so that the window stays responsive."""
        if self.screen is not None:
            self._pygame.event.pump()

    def close(self) -> None:
        """Close the window (nothing when it is not open)."""
        if self._clock is not None:
            self._pygame.display.quit()
            self._clock = None

    def _open(self, width: int, height: int) -> Any:
        """Open the window at ``width`` x ``height`` pixels; its surface."""
        self._pygame.display.init()
        self._pygame.display.set_caption(self.title)
        self._clock = self._pygame.time.Clock()
        return self._pygame.display.set_mode((width, height))
