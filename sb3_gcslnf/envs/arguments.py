"""Checks of the envs' constructor arguments: one function per kind of rule, one wording per rule.

Every env of the package checks each of its arguments when it is built. A check raises a ValueError that names the
argument, what it may be and the value it got ("obstacle_radius must be a finite number in [0, 1) so that free
space remains, got 5.0") and returns nothing: the envs keep the values they were given, so valid arguments behave
exactly as before. :func:`rejection_sample` bounds the envs' samplers of free positions, which would otherwise
loop forever where arguments leave (almost) no free space.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

import numpy as np

# The largest float32: the envs' observations are float32, so their bounds must not exceed it.
FLOAT32_MAX = float(np.finfo(np.float32).max)
# How many uniform draws a sampler of free positions makes before it gives up: it does where arguments leave free
# less than about 1e-3 of the map (the registered envs leave most of it free, the obstacle's disc at least 21 %).
SAMPLING_TRIES = 10_000

Sample = TypeVar("Sample")


def is_finite_number(value: Any) -> bool:
    """A real number (not a bool, not a string or an array) that is neither NaN nor infinite."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)


def interval(low: float, high: float, low_open: bool = False, high_open: bool = False) -> str:
    """How the rules name the finite numbers from ``low`` to ``high``: "positive and finite", "[0, 1)"..."""
    if low == 0 and high == math.inf:
        return "positive and finite" if low_open else "non-negative and finite"
    if low == -math.inf and high == math.inf:
        return "a finite number"
    left = "(" if low_open or low == -math.inf else "["
    right = ")" if high_open or high == math.inf else "]"
    return f"a finite number in {left}{low:.6g}, {high:.6g}{right}"


def _inside(value: float, low: float, high: float, low_open: bool, high_open: bool) -> bool:
    above = value > low if low_open else value >= low
    below = value < high if high_open else value <= high
    return above and below


def refuse(name: str, allowed: str, value: Any, reason: str = "", optional: bool = False) -> ValueError:
    """The error of every rule: "{name} must be {allowed}[, or None][ {reason}], got {value!r}"."""
    or_none = ", or None" if optional else ""
    because = f" {reason}" if reason else ""
    return ValueError(f"{name} must be {allowed}{or_none}{because}, got {value!r}")


def number(
    name: str,
    value: Any,
    low: float = -math.inf,
    high: float = math.inf,
    *,
    low_open: bool = False,
    high_open: bool = False,
    reason: str = "",
    optional: bool = False,
) -> None:
    """``value`` must be a finite number from ``low`` to ``high`` (closed ends unless said open); None too where
    ``optional``. ``reason`` ends the message ("so that free space remains")."""
    if optional and value is None:
        return
    if not (is_finite_number(value) and _inside(value, low, high, low_open, high_open)):
        raise refuse(name, interval(low, high, low_open, high_open), value, reason, optional)


def positive(name: str, value: Any, *, reason: str = "", optional: bool = False) -> None:
    """``value`` must be a finite number > 0 (None too where ``optional``)."""
    number(name, value, 0.0, low_open=True, reason=reason, optional=optional)


def non_negative(name: str, value: Any, *, reason: str = "") -> None:
    """``value`` must be a finite number >= 0."""
    number(name, value, 0.0, reason=reason)


def observation_bound(name: str, value: Any) -> None:
    """A positive length that bounds a float32 observation: finite, > 0 and at most float32's largest number."""
    positive(name, value)
    number(name, value, 0.0, FLOAT32_MAX, low_open=True, reason="so that float32 observations stay finite")


def integer(name: str, value: Any, low: int) -> None:
    """``value`` must be an integer (not a bool) >= ``low``."""
    if not (isinstance(value, numbers.Integral) and not isinstance(value, bool) and int(value) >= low):
        raise refuse(name, f"an integer >= {low}", value)


def instance(name: str, value: Any, kind: type) -> None:
    """``value`` must be a ``kind`` (e.g. a FourRoomLayout)."""
    if not isinstance(value, kind):
        raise refuse(name, f"a {kind.__name__}", value)


def _is_choice(value: Any, choice: str | None) -> bool:
    return value is None if choice is None else isinstance(value, str) and value == choice


def choice(name: str, value: Any, choices: Sequence[str | None]) -> None:
    """``value`` must be one of ``choices`` (strings, and None where None is allowed)."""
    if not any(_is_choice(value, allowed) for allowed in choices):
        raise refuse(name, f"one of {', '.join(map(repr, choices))}", value)


def render_mode_choice(value: Any, modes: Sequence[str]) -> None:
    """``render_mode`` must be one of the env's ``metadata["render_modes"]`` or None."""
    choice("render_mode", value, (*modes, None))


def finite_array(
    name: str, value: Any, shape: tuple[int, ...], what: str, low: float, high: float, *, open_: bool, reason: str
) -> np.ndarray:
    """``value`` as a float array of ``shape`` (exactly; with a -1, any array that reshapes to it), each entry a
    finite number from ``low`` to ``high`` (open ends where ``open_``); ``what`` describes it ("a point (x, y)")."""
    allowed = f"{what}, each coordinate {interval(low, high, open_, open_)}"
    if isinstance(value, (str, bytes)):  # numpy would read "1" as the number 1
        raise refuse(name, allowed, value, reason)
    try:
        array = np.asarray(value, dtype=float).reshape(shape)
        entries = list(np.asarray(value, dtype=object).flat)  # the values given, bools and strings kept apart
    except (TypeError, ValueError):
        raise refuse(name, allowed, value, reason) from None
    exact = -1 in shape or np.shape(value) == shape
    if not (exact and all(is_finite_number(entry) and _inside(entry, low, high, open_, open_) for entry in entries)):
        raise refuse(name, allowed, value, reason)
    return array


def point_inside(name: str, value: Any, bound: float, *, reason: str) -> np.ndarray:
    """``value`` as a float point (x, y) of the open square ``(-bound, bound)^2``."""
    return finite_array(name, value, (2,), "a point (x, y)", -bound, bound, open_=True, reason=reason)


def rectangles(name: str, value: Any, low: float, high: float, *, reason: str) -> np.ndarray:
    """``value`` as an (n, 4) float array of rectangles ``(x_min, y_min, x_max, y_max)``, each coordinate a finite
    number in ``[low, high]``, the minima not above the maxima."""
    what = "rectangles (x_min, y_min, x_max, y_max) with x_min <= x_max and y_min <= y_max"
    boxes = finite_array(name, value, (-1, 4), what, low, high, open_=False, reason=reason)
    shape = np.shape(value)  # one rectangle, rows of them, or none
    if not (shape in ((4,), (0,)) or (len(shape) == 2 and shape[1] == 4)) or np.any(boxes[:, :2] > boxes[:, 2:]):
        raise refuse(name, f"{what}, each coordinate {interval(low, high)}", value, reason)
    return boxes


def rejection_sample(draw: Callable[[], Sample], accept: Callable[[Sample], bool], what: str, arguments: str) -> Sample:
    """The first of ``draw()``'s samples that ``accept`` takes, in at most ``SAMPLING_TRIES`` draws; a ValueError
    naming ``arguments`` (e.g. "obstacle_radius=0.99, bound=1.0") after that, instead of an endless loop."""
    for _ in range(SAMPLING_TRIES):
        sample = draw()
        if accept(sample):
            return sample
    raise ValueError(
        f"no {what} found in {SAMPLING_TRIES} uniform draws: the arguments {arguments} leave (almost) no free space"
    )
