"""Car-racing point mass with continuous actions (paper section 5.4.2).

State (x, y, vx, vy) with the position in ``[-bound, bound]^2``. The action is
4-d in [-1, 1]: (gas_x, gas_y, brake_x, brake_y). Each entry maps to a pedal
level (a + 1) / 2 in [0, 1]; gas accelerates towards +x / +y, the brake
towards -x / -y, so the acceleration is ``max_accel * (gas - brake) / 2`` per
axis and the zero action coasts (``brake="reverse"``, the default). The paper
says only "gas usage and braking force in the x and y directions"; with
``brake="stop"`` the gas entry is a signed acceleration ``max_accel * gas`` and
the brake pedal (b + 1) / 2 takes up to ``max_accel * dt`` per step off that
axis's speed without reversing it, so a car stops by braking rather than by
cancelling its velocity exactly. Semi-implicit Euler with time step ``dt``:
``v <- clip(v + acceleration * dt, -max_speed, max_speed)`` per axis, then
``p <- p + v * dt``; at the map border the position is clipped and that
velocity component set to 0. A move refused by ``is_move_allowed`` (walls,
in the 4-room subclass) leaves the car where it was, stopped (v = 0). No
noise. Start: uniform position at rest; goal: uniform position with zero
velocity, so ``desired_goal = (gx, gy, 0, 0)``. ``info`` adds
``position_distance`` and ``velocity_distance`` (= speed). Defaults:
dt = 0.1, max_accel = 1, max_speed = 1; horizon T = 50 (a rest-to-rest
crossing of the map's diagonal takes about 38 steps). The scripted policy
:func:`car_pd` is a PD controller towards the goal.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from sb3_gcslnf.envs.arguments import FLOAT32_MAX, choice, number, observation_bound, positive
from sb3_gcslnf.envs.canvas import BLUE, GREEN, RED, Canvas
from sb3_gcslnf.envs.goal_env import GoalEnv
from sb3_gcslnf.envs.registry import EnvEntry


class CarPointMassEnv(GoalEnv):
    """:param bound: the map is ``[-bound, bound]^2``.
    :param dt: integration time step.
    :param max_accel: acceleration at full gas with no brake (and vice versa).
    :param max_speed: bound on each velocity component (these four: finite, > 0).
    :param brake: ``"reverse"``: the brake accelerates towards -x / -y; ``"stop"``: it slows the car towards rest.
    """

    BRAKES = ("reverse", "stop")

    def __init__(
        self,
        bound: float = 1.0,
        dt: float = 0.1,
        max_accel: float = 1.0,
        max_speed: float = 1.0,
        reward_type: str = "sparse",
        distance_threshold: float = 0.05,
        render_mode: str | None = None,
        brake: str = "reverse",
    ):
        super().__init__(reward_type=reward_type, distance_threshold=distance_threshold, render_mode=render_mode)
        choice("brake", brake, self.BRAKES)
        observation_bound("bound", bound)
        positive("max_accel", max_accel)
        positive("dt", dt)
        number("dt", dt, 0.0, FLOAT32_MAX / max_accel, low_open=True, reason="so that max_accel * dt stays finite")
        observation_bound("max_speed", max_speed)
        self.bound, self.dt, self.max_accel, self.max_speed, self.brake = bound, dt, max_accel, max_speed, brake
        high = np.array([bound, bound, max_speed, max_speed], dtype=np.float32)
        box = spaces.Box(-high, high, dtype=np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        self.position, self.velocity, self.goal = np.zeros(2), np.zeros(2), np.zeros(2)

    def is_move_allowed(self, start: np.ndarray, end: np.ndarray) -> bool:
        """Walls override this; the open map allows every move."""
        return True

    def acceleration(self, action: np.ndarray) -> np.ndarray:
        """The pedals' acceleration per axis (with ``brake="stop"``: the gas alone)."""
        action = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        if self.brake == "stop":
            return self.max_accel * action[:2]
        gas, brake = (action[:2] + 1) / 2, (action[2:] + 1) / 2
        return self.max_accel * (gas - brake)

    def next_velocity(self, action: np.ndarray) -> np.ndarray:
        """The velocity after one step of ``action``, before the border and the walls."""
        velocity = self.velocity + self.acceleration(action) * self.dt
        if self.brake == "stop":
            slowing = self.max_accel * (np.clip(action[2:], -1.0, 1.0) + 1) / 2 * self.dt
            velocity = np.sign(velocity) * np.maximum(np.abs(velocity) - slowing, 0.0)
        return np.clip(velocity, -self.max_speed, self.max_speed)

    def _observation(self) -> dict[str, np.ndarray]:
        state = np.concatenate([self.position, self.velocity]).astype(np.float32)
        goal = np.concatenate([self.goal, np.zeros(2)]).astype(np.float32)
        return {"observation": state, "achieved_goal": state.copy(), "desired_goal": goal}

    def _extra_distances(self) -> dict[str, float]:
        return {
            "position_distance": float(np.linalg.norm(self.position - self.goal)),
            "velocity_distance": float(np.linalg.norm(self.velocity)),
        }

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self.position = self.np_random.uniform(-self.bound, self.bound, size=2)
        self.velocity = np.zeros(2)
        self.goal = self.np_random.uniform(-self.bound, self.bound, size=2)
        return self._reset_result()

    def step(self, action):
        velocity = self.next_velocity(np.asarray(self._checked_action(action), dtype=float))
        unclipped = self.position + velocity * self.dt
        target = np.clip(unclipped, -self.bound, self.bound)
        velocity[target != unclipped] = 0.0
        if self.is_move_allowed(self.position, target):
            self.position, self.velocity = target, velocity
        else:
            self.velocity = np.zeros(2)
        return self._step_result()

    def draw_map(self, canvas: Canvas) -> None:
        """Walls; the open map draws nothing."""

    def _canvas(self) -> Canvas:
        return Canvas(-self.bound, self.bound)

    def draw(self, canvas: Canvas) -> None:
        self.draw_map(canvas)
        canvas.star(self.goal, 0.08 * self.bound, GREEN)
        canvas.segment(self.position, self.position + self.velocity, 0.015 * self.bound, BLUE)
        canvas.disc(self.position, 0.04 * self.bound, RED)


def car_pd(env: CarPointMassEnv, obs: dict[str, np.ndarray], kp: float = 4.0, kd: float = 4.0) -> np.ndarray:
    """Scripted policy: acceleration kp * (goal - position) - kd * velocity, as gas (+) and brake (-) pedals
    (with ``brake="stop"``: as signed gas, brake released)."""
    state, goal = obs["observation"], obs["desired_goal"]
    accel = kp * (goal[:2] - state[:2]) - kd * state[2:]
    u = np.clip(accel / env.max_accel, -1.0, 1.0)
    brake = -np.ones(2) if env.brake == "stop" else -u  # "reverse": max_accel * (gas - brake) / 2 = accel
    return np.concatenate([u, brake]).astype(np.float32)


CAR_POINT_MASS_ENTRY = EnvEntry(
    id="sb3_gcslnf/CarPointMass-v0",
    entry_point="sb3_gcslnf.envs.car:CarPointMassEnv",
    max_episode_steps=50,
    table_metrics=("position_distance", "velocity_distance"),
    scripted_policy=car_pd,
    scripted_policy_name="PD controller",
)
