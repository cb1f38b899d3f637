"""Object pushing (paper section 5.1.6), a discrete, 2-D version of Fetch Push.

An end-effector point and a square puck (side 0.2) on ``[-0.5, 0.5]^2``.
Observation, achieved and desired goal: (ee_x, ee_y, puck_x, puck_y). The end
effector makes the five point-mass moves (up, down, left, right, stay) of
0.05 plus N(0, 0.01^2) noise per coordinate, clipped to the map.

Contact rule: when the end point of a move lies in the (closed) puck square,
the end effector pushes: the puck translates by the same noisy move, its
centre clipped to ``[-0.4, 0.4]^2`` so it stays wholly on the map, and the end
effector advances by the puck's actual displacement. The end effector thus
never enters the puck, and a puck against the border does not move further.
Starts are uniform (end effector on the map, puck centre in ``[-0.4, 0.4]^2``)
with the end effector outside the puck; goals are uniform with the puck's centre
anywhere on the map (``goal_region="map"``, the reading the calibration on the
paper's baseline columns chose; ``goal_region=None`` keeps goals where starts
are). ``info`` adds ``puck_distance`` and ``ee_distance``. Horizon T = 50. The scripted policy
:func:`push_then_return` pushes the puck to its goal, then brings the end
effector to its own.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from sb3_gcslnf.envs.arguments import choice, non_negative, number, observation_bound, positive, rejection_sample
from sb3_gcslnf.envs.canvas import BLUE, GREEN, RED, Canvas
from sb3_gcslnf.envs.goal_env import GoalEnv
from sb3_gcslnf.envs.point_mass import MOVES, STAY, move_towards
from sb3_gcslnf.envs.registry import EnvEntry

PALE_GREEN = (170, 225, 180)


class PusherEnv(GoalEnv):
    """:param puck_size: side of the square puck, in ``(0, 2 bound)``.
    :param bound: the map is ``[-bound, bound]^2``.
    :param puck_region: where the puck's centre may lie (its starts, goals and pushes), which the paper leaves
        open: ``"inside"`` (the whole puck on the map, centre in ``[-(bound - puck_size/2), bound - puck_size/2]^2``)
        or ``"map"`` (the centre anywhere on the map, as "initial states and goals are uniformly selected from the
        state space" reads for the observation's range).
    :param goal_region: where the puck's goal centre may lie: ``"map"`` (anywhere on the map, the observation's
        range, while starts and pushes keep to ``puck_region``: goals "uniformly selected from the state space",
        starts of a whole puck) or None (as ``puck_region``).
    :param ee_size: side of the end effector's square body (0: a point), in ``[0, 2 bound - puck_size)``; it pushes
        when its body at a move's end point overlaps the puck.
    """

    PUCK_REGIONS = ("inside", "map")
    GOAL_REGIONS = ("map", None)

    def __init__(
        self,
        step_size: float = 0.05,
        noise_std: float = 0.01,
        bound: float = 0.5,
        puck_size: float = 0.2,
        reward_type: str = "sparse",
        distance_threshold: float = 0.05,
        render_mode: str | None = None,
        puck_region: str = "inside",
        ee_size: float = 0.0,
        goal_region: str | None = "map",
    ):
        super().__init__(reward_type=reward_type, distance_threshold=distance_threshold, render_mode=render_mode)
        choice("puck_region", puck_region, self.PUCK_REGIONS)
        choice("goal_region", goal_region, self.GOAL_REGIONS)
        positive("step_size", step_size)
        non_negative("noise_std", noise_std)
        observation_bound("bound", bound)
        number(
            "puck_size", puck_size, 0.0, 2 * bound, low_open=True, high_open=True, reason="so that the puck fits on the map"
        )
        room = 2 * bound - puck_size
        number("ee_size", ee_size, 0.0, room, high_open=True, reason="so that the end effector fits beside the puck")
        self.step_size, self.noise_std = step_size, noise_std
        self.bound, self.puck_size, self.puck_region, self.ee_size = bound, puck_size, puck_region, ee_size
        self.puck_limit = bound - puck_size / 2 if puck_region == "inside" else bound
        self.goal_region = goal_region
        self.goal_limit = self.puck_limit if goal_region is None else bound
        box = spaces.Box(-bound, bound, shape=(4,), dtype=np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Discrete(len(MOVES))
        self.ee, self.puck = np.zeros(2), np.zeros(2)
        self.goal = np.zeros(4)

    def touches_puck(self, point: np.ndarray, puck: np.ndarray | None = None) -> bool:
        """Whether the end effector at ``point`` (its body, ``ee_size``) meets the closed puck square (centred at
        ``puck``, default the current one)."""
        puck = self.puck if puck is None else puck
        return bool(np.max(np.abs(point - puck)) <= (self.puck_size + self.ee_size) / 2)

    def _sample_state(self, puck_limit: float) -> np.ndarray:
        """The end effector uniform on the map, the puck's centre uniform in ``[-puck_limit, puck_limit]^2``, apart."""

        def draw() -> tuple[np.ndarray, np.ndarray]:
            ee = self.np_random.uniform(-self.bound, self.bound, size=2)
            return ee, self.np_random.uniform(-puck_limit, puck_limit, size=2)

        arguments = f"bound={self.bound!r}, puck_size={self.puck_size!r}, ee_size={self.ee_size!r}"
        ee, puck = rejection_sample(draw, lambda state: not self.touches_puck(*state), "state of PusherEnv", arguments)
        return np.concatenate([ee, puck])

    def _observation(self) -> dict[str, np.ndarray]:
        state = np.concatenate([self.ee, self.puck]).astype(np.float32)
        return {"observation": state, "achieved_goal": state.copy(), "desired_goal": self.goal.astype(np.float32)}

    def _extra_distances(self) -> dict[str, float]:
        return {
            "puck_distance": float(np.linalg.norm(self.puck - self.goal[2:])),
            "ee_distance": float(np.linalg.norm(self.ee - self.goal[:2])),
        }

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        state = self._sample_state(self.puck_limit)
        self.ee, self.puck = state[:2], state[2:]
        self.goal = self._sample_state(self.goal_limit)
        return self._reset_result()

    def step(self, action):
        move = MOVES[self._checked_action(action)] * self.step_size + self.np_random.normal(0.0, self.noise_std, size=2)
        target = np.clip(self.ee + move, -self.bound, self.bound)
        if self.touches_puck(target):
            new_puck = np.clip(self.puck + move, -self.puck_limit, self.puck_limit)
            self.ee = np.clip(self.ee + (new_puck - self.puck), -self.bound, self.bound)
            self.puck = new_puck
        else:
            self.ee = target
        return self._step_result()

    def _canvas(self) -> Canvas:
        return Canvas(-self.bound, self.bound)

    def draw(self, canvas: Canvas) -> None:
        self._draw_puck(canvas, self.goal[2:], PALE_GREEN)
        self._draw_puck(canvas, self.puck, BLUE)
        canvas.star(self.goal[:2], 0.04, GREEN)
        canvas.disc(self.ee, 0.02, RED)

    def _draw_puck(self, canvas: Canvas, center: np.ndarray, color) -> None:
        (x0, y0), (x1, y1) = center - self.puck_size / 2, center + self.puck_size / 2
        canvas.rect(x0, y0, x1, y1, color)


def push_then_return(env: PusherEnv, obs: dict[str, np.ndarray]) -> int:
    """Scripted policy: push the puck along x, then along y, from behind; then bring the end effector to its goal."""
    ee, puck, goal = obs["observation"][:2], obs["observation"][2:], obs["desired_goal"]
    tolerance = env.step_size / 2
    for axis in (0, 1):
        offset = goal[2 + axis] - puck[axis]
        if abs(offset) > tolerance:
            return get_behind_and_push(env, ee, puck, axis, np.sign(offset), offset)
    action = move_towards(goal[:2] - ee, tolerance)
    if action != STAY and env.touches_puck(ee + env.step_size * MOVES[action], puck):
        return step_aside(env, ee, puck, other_axis=1 if MOVES[action][0] else 0)
    return action


def get_behind_and_push(env: PusherEnv, ee: np.ndarray, puck: np.ndarray, axis: int, direction: float, offset: float) -> int:
    """Reach the spot behind the puck (seen along ``direction`` on ``axis``) without touching it, then push."""
    half, tolerance, other = env.puck_size / 2, env.step_size / 2, 1 - axis
    behind_spot = puck.copy()
    behind_spot[axis] -= direction * (half + 0.03)
    behind_spot = np.clip(behind_spot, -env.bound, env.bound)
    if np.max(np.abs(ee - behind_spot)) < tolerance:
        return move_towards(np.eye(2)[axis] * offset, 0.0)
    if direction * (ee[axis] - behind_spot[axis]) <= tolerance:  # already on the back side
        return move_towards(behind_spot - ee, 0.0)
    if abs(ee[other] - puck[other]) < half + 0.03:  # in the puck's lane: leave it sideways
        return step_aside(env, ee, puck, other)
    return move_towards(-direction * np.eye(2)[axis], 0.0)  # go round to the back side


def step_aside(env: PusherEnv, ee: np.ndarray, puck: np.ndarray, other_axis: int) -> int:
    """Move along ``other_axis`` away from the puck's centre, to the side where the map leaves room to pass."""
    side = 1.0 if ee[other_axis] >= puck[other_axis] else -1.0
    if abs(puck[other_axis] + side * (env.puck_size / 2 + 0.05)) > env.bound:
        side = -side
    return move_towards(side * np.eye(2)[other_axis], 0.0)


PUSHER_ENTRY = EnvEntry(
    id="sb3_gcslnf/Pusher-v0",
    entry_point="sb3_gcslnf.envs.pusher:PusherEnv",
    max_episode_steps=50,
    table_metrics=("puck_distance", "ee_distance"),
    scripted_policy=push_then_return,
    scripted_policy_name="push then return",
)
