"""The rows of the paper's Tables 3 and 4: which env, which protocol, which metrics, and the paper's figures.

The figures are quoted from the paper (final distance to the goal, mean over 5 seeds, lower is better),
for reading our results against; each row's metrics are the env's ``info`` keys that the env registry
lists as its ``table_metrics``. ``steps`` is our budget (the paper states none), the same for every
algorithm of a row. Beside the paper's columns each row has extra ones (``EXTRA_3``, ``EXTRA_4``): the
baselines a user of the SB3 ecosystem would pick, with rl-zoo3's settings, for which the paper has no figure.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

TABLE_3 = ("gcslnf", "gcsl", "her_dqn", "her_a2c", "wgcsl", "crl")  # discrete envs, the paper's column order
TABLE_4 = ("gcslnf", "gcsl", "her_ddpg", "crl")  # continuous envs
EXTRA_3 = ("her_dqn_tuned", "her_dqn_learned")  # extra columns after the paper's, not in the paper
EXTRA_4 = ("her_tqc", "her_ddpg_learned")
EXTRAS = {TABLE_3: EXTRA_3, TABLE_4: EXTRA_4}  # the paper's columns -> the extra ones after them
# TQC + HER takes rl-zoo3's entry for the task most like the row's: its FetchReach-v1 entry where the agent reaches
# a goal (Fetch Reach, the cars), its FetchPush-v1 entry (make_her_tqc's default) for Fetch Push
TQC_REACH = {"her_tqc": {"entry": "FetchReach"}}
# env -> the greedy final distance the speed benchmark and the sweeps' time-to-target tables time the runs to
TIME_TO_TARGET = {"sb3_gcslnf/PointMass-v0": 0.10, "sb3_gcslnf/FourRoom-v0": 0.60}


class PaperFigure(NamedTuple):
    """A figure of the paper's tables: mean +- std over its 5 seeds."""

    mean: float
    std: float


@dataclass(frozen=True)
class TableRow:
    """One row of Table 3 or 4.

    :param name: the row's key.
    :param env_id: the registered env it runs on.
    :param steps: env steps of every run of the row.
    :param paper: metric (``info`` key) -> algorithm name -> the paper's figure.
    :param initial_bias: whether each model first gets the initial-bias protocol (section 5.1.2).
    :param algorithm_kwargs: algorithm name -> constructor arguments this row changes (the paper's exceptions, and
        the measured choices of a row where the paper is silent).
    :param extra_algorithms: the columns after the paper's (registry names), which the paper has no figure for.
    :param final_episodes: greedy episodes of each run's final evaluation (the same for every algorithm of the row).
    :param curve_on_final_set: the learning curve's points play the first episodes of the final evaluation (the
        same reset seeds), so that the curve's last point and the table agree up to the number of episodes.
    """

    name: str
    env_id: str
    steps: int
    paper: dict[str, dict[str, PaperFigure]]
    initial_bias: bool = False
    algorithm_kwargs: dict[str, dict[str, Any]] = field(default_factory=dict)
    extra_algorithms: tuple[str, ...] = ()
    final_episodes: int = 100
    curve_on_final_set: bool = False

    @property
    def algorithms(self) -> tuple[str, ...]:
        """The paper's algorithms of the row (registry names), in the paper's column order."""
        return tuple(next(iter(self.paper.values())))

    @property
    def all_algorithms(self) -> tuple[str, ...]:
        """The paper's algorithms, then the extra ones."""
        return self.algorithms + self.extra_algorithms

    @property
    def metrics(self) -> tuple[str, ...]:
        return tuple(self.paper)


def _row(name: str, env_id: str, steps: int, columns: tuple[str, ...], figures: dict[str, str], **kwargs) -> TableRow:
    """A row from the paper's cells written as "mean std mean std ...", one string per metric, with the extra
    columns of its table (``EXTRAS[columns]``)."""
    paper = {}
    for metric, cells in figures.items():
        numbers = [float(x) for x in cells.split()]
        if len(numbers) != 2 * len(columns):
            raise ValueError(f"row {name}, {metric}: {len(numbers)} numbers for {len(columns)} columns")
        paper[metric] = {a: PaperFigure(*numbers[2 * i : 2 * i + 2]) for i, a in enumerate(columns)}
    return TableRow(name, env_id, steps, paper, extra_algorithms=EXTRAS[columns], **kwargs)


# The paper's appendix C, cell by cell: mean std for each column.
ROWS: dict[str, TableRow] = {
    row.name: row
    for row in (
        _row(
            "point_mass",
            "sb3_gcslnf/PointMass-v0",
            30_000,
            TABLE_3,
            {"distance": "0.085 0.037 0.187 0.080 0.066 0.019 0.158 0.029 0.127 0.084 0.065 0.014"},
        ),
        _row(
            "initial_bias",
            "sb3_gcslnf/PointMass-v0",
            30_000,
            TABLE_3,
            {"distance": "0.108 0.106 1.184 0.022 1.187 0.044 0.748 0.347 0.756 0.030 0.113 0.091"},
            initial_bias=True,
            # appendix A: GCSL starts with 200 random trajectories "in all of the environments except" this one
            algorithm_kwargs={"gcsl": {"random_episodes": 0}},
        ),
        _row(
            "obstacle",
            "sb3_gcslnf/PointMassObstacle-v0",
            30_000,
            TABLE_3,
            {"distance": "0.152 0.015 0.341 0.050 0.299 0.031 0.481 0.105 0.364 0.034 0.213 0.038"},
            # with 100 final episodes, which of them the disc blocks moved a figure by more than the columns differ
            final_episodes=500,
            curve_on_final_set=True,
        ),
        _row(
            "four_room",
            "sb3_gcslnf/FourRoom-v0",
            30_000,
            TABLE_3,
            {"distance": "0.495 0.089 0.781 0.066 0.658 0.075 1.153 0.312 0.775 0.052 0.668 0.070"},
        ),
        _row(
            "lidar",
            "sb3_gcslnf/LidarNav-v0",
            50_000,
            TABLE_3,
            {
                "orientation_distance": "0.555 0.070 0.749 0.087 1.597 0.086 1.520 0.099 0.654 0.147 1.227 0.096",
                "position_distance": "0.344 0.060 0.435 0.040 0.734 0.030 0.879 0.058 0.379 0.043 0.659 0.033",
            },
        ),
        _row(
            "pusher",
            "sb3_gcslnf/Pusher-v0",
            50_000,
            TABLE_3,
            {
                "puck_distance": "0.078 0.009 0.306 0.035 0.463 0.005 0.458 0.008 0.334 0.031 0.465 0.019",
                "ee_distance": "0.205 0.0158 0.384 0.019 0.321 0.037 0.345 0.112 0.445 0.016 0.440 0.022",
            },
        ),
        _row(
            "car_point_mass",
            "sb3_gcslnf/CarPointMass-v0",
            50_000,
            TABLE_4,
            {
                "position_distance": "0.043 0.019 0.037 0.010 0.133 0.222 0.173 0.007",
                "velocity_distance": "0.013 0.008 0.016 0.004 0.054 0.023 0.256 0.008",
            },
            algorithm_kwargs=TQC_REACH,
        ),
        _row(
            "car_four_room",
            "sb3_gcslnf/CarFourRoom-v0",
            50_000,
            TABLE_4,
            {
                "position_distance": "0.387 0.077 1.267 0.045 0.457 0.021 0.296 0.055",
                "velocity_distance": "0.095 0.011 0.233 0.030 0.076 0.004 0.246 0.009",
            },
            # the paper names no offsets' distribution: on the car four-room geometric 0.9 beats GCSL-NF's uniform
            # Box default at every one of 5 seeds (the docs' sweeps)
            algorithm_kwargs={**TQC_REACH, "gcslnf": {"future_discount": 0.9}},
        ),
        _row(
            "fetch_reach",
            "sb3_gcslnf/FetchReach-v0",
            50_000,
            TABLE_4,
            {"distance": "0.036 0.003 0.013 0.013 0.079 0.021 0.035 0.002"},
            algorithm_kwargs=TQC_REACH,
        ),
        _row(
            "fetch_push",
            "sb3_gcslnf/FetchPush-v0",
            50_000,
            TABLE_4,
            {"distance": "0.049 0.014 0.165 0.009 0.171 0.003 0.060 0.007"},
        ),
    )
}
