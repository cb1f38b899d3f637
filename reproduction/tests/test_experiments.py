"""The experiment grid: a tiny grid end to end on embedded Ray, resumed runs, and the report's tables on
fabricated result files whose means are known."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from gcslnf_reproduction import runs
from gcslnf_reproduction.__main__ import main
from gcslnf_reproduction.grid import grid, pending
from gcslnf_reproduction.identity import cell_hash, configuration, configuration_hash, plain
from gcslnf_reproduction.readings import READINGS
from gcslnf_reproduction.report import BOUNDS, aggregate, load_results, normalised_scores, report, row_lines
from gcslnf_reproduction.runs import run
from gcslnf_reproduction.spec import RunSpec, build_model
from gcslnf_reproduction.tables import EXTRA_3, ROWS, TABLE_3
from reproduction.tests.grid_runs import killed_after_the_first_checkpoint
from sb3_gcslnf.common.checkpoints import checkpoint_steps

TINY = ["--rows", "point_mass", "--seeds", "0", "--steps", "1000", "--eval-freq", "500", "--eval-episodes", "3",
        "--final-episodes", "5"]  # fmt: skip


def test_a_tiny_grid_runs_on_embedded_ray_resumes_and_reports(tmp_path, capsys):
    results = tmp_path / "runs"
    main(["run", "--algos", "gcslnf", "her_dqn", *TINY, "--results", str(results)])
    files = sorted(results.glob("point_mass/*.json"))
    assert [path.name for path in files] == ["point_mass__gcslnf__seed0.json", "point_mass__her_dqn__seed0.json"]
    result = json.loads(files[0].read_text())
    assert [point["steps"] for point in result["curve"]] == [500, 1000]
    assert 0 < result["curve"][-1]["train/original_fraction"] < 1  # the training means of figure 7
    assert 0 < result["curve"][0]["learn_seconds"] < result["curve"][1]["learn_seconds"] == result["learn_seconds"]
    assert set(result["final"]) == {"distance", "is_success"} and result["configuration"]["hyperparameters"]["alpha"] == 0.2
    assert result["steps_per_second"] > 0 and result["versions"]["stable-baselines3"]
    assert not (results / ".checkpoints").exists()  # finished runs keep no checkpoint, nor an empty folder for them
    assert result["configuration_hash"] == configuration_hash(result["configuration"]) and result["format"] == 2

    kept = files[1].read_text()
    files[0].unlink()
    main(["run", "--algos", "gcslnf", "her_dqn", *TINY, "--results", str(results)])
    assert "2 runs, 1 finished before, 1 to run" in capsys.readouterr().out
    assert files[0].exists() and files[1].read_text() == kept  # the finished run was not repeated

    main(["report", "--results", str(results), "--bounds", str(BOUNDS)])
    tables = (tmp_path / "tables.md").read_text()
    assert "| point_mass (1000 steps) | final distance | 1.098 / 1.061 | ours |" in tables and "missing" in tables
    assert (tmp_path / "figures" / "point_mass.png").stat().st_size > 0
    assert (tmp_path / "figures" / "point_mass_finals.png").stat().st_size > 0  # the results page leads with these
    assert tables.index("](figures/point_mass_finals.png)") < tables.index("| point_mass (1000 steps)")
    assert not (tmp_path / "figures" / "four_room_finals.png").exists()  # a row without runs draws nothing


def test_a_run_killed_between_evaluations_resumes_from_its_last_checkpoint(tmp_path, monkeypatch):
    spec = RunSpec("gcslnf", "point_mass", 0, steps=750, eval_freq=250, eval_episodes=2, final_episodes=2)
    killed_after_the_first_checkpoint(spec, tmp_path, monkeypatch)
    assert checkpoint_steps(spec.checkpoint_folder(tmp_path)) == [250]
    with pytest.warns(UserWarning, match="dropped"):  # the checkpoint's running episode
        result = run(spec, tmp_path)
    assert result["resumed_at_steps"] == [250]
    assert [point["steps"] for point in result["curve"]] == [250, 500, 750]
    assert result["updates"] > 0


def test_an_uninterrupted_run_repeats_bit_for_bit(tmp_path):
    spec = RunSpec("gcslnf", "point_mass", 3, steps=500, eval_freq=250, eval_episodes=2, final_episodes=3)
    first, second = (run(spec, tmp_path / folder) for folder in ("first", "second"))
    assert first["final"] == second["final"]
    assert [point["distance"] for point in first["curve"]] == [point["distance"] for point in second["curve"]]
    assert first["curve"][-1]["train/loss_plus"] == second["curve"][-1]["train/loss_plus"]


def test_the_grid_takes_its_rows_algorithms_and_budgets_from_the_registries(tmp_path):
    specs = grid(None, ["pusher", "car_point_mass"], [0, 1], None)
    assert {(spec.row, spec.algo) for spec in specs} == {
        *(("pusher", algo) for algo in (*TABLE_3, *EXTRA_3)),  # the paper's columns and the extra ones
        *(("car_point_mass", algo) for algo in ROWS["car_point_mass"].all_algorithms),
    }
    assert {spec.steps for spec in specs} == {50_000} and len(specs) == 2 * (8 + 6)
    assert [spec.algo for spec in grid(["gcslnf"], ["four_room"], [0], 999)] == ["gcslnf"]
    fabricate(tmp_path, "pusher", "gcslnf", [0.1], steps=50_000)
    todo, notes = pending(specs, tmp_path)
    assert todo == specs[1:] and specs[0].name not in notes and set(notes.values()) == {"missing"}


def fabricate(results: Path, row: str, algo: str, distances: list[float], steps: int = 30_000) -> None:
    """Result files of ``row`` x ``algo``, one per seed, with the given final distances and the current
    configuration of a run of ``steps``."""
    for seed, distance in enumerate(distances):
        spec = RunSpec(algo, row, seed, steps)
        configuration_ = configuration(spec)
        curve = [{"steps": steps // 2, "distance": 2 * distance}, {"steps": steps, "distance": distance}]
        final = {metric: distance for metric in ROWS[row].metrics}
        result = {"format": 2, "configuration": configuration_, "configuration_hash": configuration_hash(configuration_),
                  "final": final, "curve": curve, "versions": {"torch": "x"}}  # fmt: skip
        path = spec.result_file(results)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(result))


def test_the_table_shows_mean_std_and_seeds_bolds_the_best_and_marks_missing_cells(tmp_path):
    fabricate(tmp_path, "point_mass", "gcslnf", [0.1, 0.2, 0.3])
    fabricate(tmp_path, "point_mass", "gcsl", [0.4, 0.5])
    ours, paper = row_lines(ROWS["point_mass"], load_results(tmp_path))
    cells = ours.split(" | ")
    assert cells[4:] == ["**0.200 ± 0.082** (3)", "0.450 ± 0.050 (2)", *["missing"] * 5, "missing |"]  # 6 + 2 extra
    assert "**0.065 ± 0.014**" in paper and paper.count("**") == 2  # the paper's best of the row: CGCRL


def test_the_extra_columns_come_after_the_papers_with_no_figure_of_the_paper(tmp_path):
    fabricate(tmp_path, "point_mass", "gcslnf", [0.1, 0.2, 0.3])
    fabricate(tmp_path, "point_mass", "her_dqn_tuned", [0.05, 0.07])
    ours, paper = row_lines(ROWS["point_mass"], load_results(tmp_path))
    assert ours.split(" | ")[4:] == [
        "0.200 ± 0.082 (3)",
        *["missing"] * 5,
        "**0.060 ± 0.010** (2)",
        "missing |",
    ]  # best of all
    assert paper.endswith("| **0.065 ± 0.014** | — | — |")  # the paper's best among its own columns; none for the extra ones
    bounds_file = tmp_path / "bounds.json"
    bounds_file.write_text(json.dumps({"bounds": {}}))
    text = report(tmp_path, tmp_path / "out", bounds_file)
    header = (
        "| row | metric | stay / random | | GCSL-NF | GCSL | HER DQN | HER A2C | W-GCSL | CGCRL | HER DQN (tuned) "
        "| HER DQN (p_phi reward) |"
    )
    assert f"{header}\n|---|---|---|---|{'---|' * 8}" in text
    assert (
        "| row | metric | stay / random | | GCSL-NF | GCSL | HER DDPG | CGCRL | TQC + HER | HER DDPG (p_phi reward) |" in text
    )
    levels = "1.102 / 1.190"  # the row's stay and random levels (levels.json)
    assert (
        f"| car_point_mass (50000 steps, no runs) | position | {levels} | ours | " + " | ".join(["missing"] * 6) + " |" in text
    )
    assert "No run was resumed from a checkpoint." in text
    resumed_file = tmp_path / "point_mass" / "point_mass__gcslnf__seed1.json"
    resumed_file.write_text(json.dumps({**json.loads(resumed_file.read_text()), "resumed_at_steps": [2500, 10000]}))
    assert "1 run was resumed from a checkpoint (point_mass/gcslnf/seed 1 at 2500, 10000 steps)" in report(
        tmp_path, tmp_path / "out", bounds_file
    )


def test_the_aggregate_takes_an_extra_column_only_where_it_has_runs_on_every_task(tmp_path):
    for row in ("point_mass", "obstacle"):
        for algo in TABLE_3:
            fabricate(tmp_path, row, algo, [0.5] * 3)
    fabricate(tmp_path, "point_mass", "her_dqn_tuned", [0.2] * 3)
    bound = {"random": {"distance": 1.0}, "scripted": {"distance": 0.0}}
    bounds = {"sb3_gcslnf/PointMass-v0": bound, "sb3_gcslnf/PointMassObstacle-v0": bound}
    scores, tasks = normalised_scores(TABLE_3, load_results(tmp_path), bounds)
    assert tasks == ["point_mass/final distance", "obstacle/final distance"] and list(scores) == list(TABLE_3)
    fabricate(tmp_path, "obstacle", "her_dqn_tuned", [0.2] * 2)
    scores, tasks = normalised_scores(TABLE_3, load_results(tmp_path), bounds)
    assert list(scores) == [*TABLE_3, "her_dqn_tuned"] and len(tasks) == 2
    np.testing.assert_allclose(scores["her_dqn_tuned"], np.full((2, 2), 0.8))  # on the 2 seeds every column has
    assert scores["gcslnf"].shape == (2, 2)
    assert "| HER DQN (tuned) | 0.800 |" in aggregate(TABLE_3, load_results(tmp_path), bounds, "Table 3", reps=50)
    # a cell kept from another configuration (†) counts as no runs: its column, or its task, is left out
    tuned, gcsl = (cell_hash(configuration(RunSpec(algo, "obstacle", 0, 30_000))) for algo in ("her_dqn_tuned", "gcsl"))
    scores, tasks = normalised_scores(TABLE_3, load_results(tmp_path), bounds, {tuned})
    assert list(scores) == list(TABLE_3) and len(tasks) == 2
    scores, tasks = normalised_scores(TABLE_3, load_results(tmp_path), bounds, {gcsl})
    assert tasks == ["point_mass/final distance"] and list(scores) == [*TABLE_3, "her_dqn_tuned"]


def test_the_aggregate_is_the_interquartile_mean_of_bound_normalised_scores(tmp_path):
    for algo, distances in zip(TABLE_3, [[0.1, 0.2, 0.3, 0.4], *[[0.5] * 4] * 5], strict=True):
        fabricate(tmp_path, "point_mass", algo, distances)
    bounds = {"sb3_gcslnf/PointMass-v0": {"random": {"distance": 1.0}, "scripted": {"distance": 0.0}}}
    scores, tasks = normalised_scores(TABLE_3, load_results(tmp_path), bounds)
    assert tasks == ["point_mass/final distance"]
    np.testing.assert_allclose(scores["gcslnf"][:, 0], [0.9, 0.8, 0.7, 0.6])
    bounds_file = tmp_path / "bounds.json"
    bounds_file.write_text(json.dumps({"bounds": bounds}))
    text = report(tmp_path, tmp_path / "out", bounds_file)
    assert "| GCSL-NF | 0.750 |" in text  # the mean of the middle two of 0.6, 0.7, 0.8, 0.9
    assert "| GCSL | 0.500 |" in text
    assert "No aggregate yet" in text  # Table 4 has no runs


def test_the_aggregate_intervals_repeat_and_leave_numpy_global_random_state_alone(tmp_path):
    for algo, distances in zip(TABLE_3, [[0.1, 0.2, 0.35, 0.6, 0.9], *[[0.5, 0.3, 0.7, 0.2, 0.4]] * 5], strict=True):
        fabricate(tmp_path, "point_mass", algo, distances)
    bounds = {"sb3_gcslnf/PointMass-v0": {"random": {"distance": 1.0}, "scripted": {"distance": 0.0}}}
    np.random.seed(7)
    before = np.random.get_state()[1].copy()
    first = aggregate(TABLE_3, load_results(tmp_path), bounds, "Table 3", reps=50)
    np.testing.assert_array_equal(np.random.get_state()[1], before)
    np.random.seed(8)  # a different global state before the second call gives the same intervals
    assert aggregate(TABLE_3, load_results(tmp_path), bounds, "Table 3", reps=50) == first


def test_the_initial_bias_row_biases_every_model_and_starts_gcsl_without_random_trajectories():
    model = build_model(RunSpec("gcsl", "initial_bias", 0, steps=100))
    assert model.random_episodes == 0 and model.learning_starts == 0
    observations = {key: np.random.default_rng(0).uniform(-1, 1, size=(200, 2)).astype(np.float32)
                    for key in ("observation", "achieved_goal", "desired_goal")}  # fmt: skip
    assert np.mean(model.predict(observations, deterministic=True)[0] == 3) > 0.95  # RIGHT
    assert build_model(RunSpec("wgcsl", "initial_bias", 0, steps=100)).random_episodes == 200


@pytest.mark.parametrize("row, reading", [(row, name) for row, readings in READINGS.items() for name in readings])
def test_every_calibration_reading_is_a_gym_make_keyword_set_that_changes_the_run_identity(row, reading):
    kwargs = READINGS[row][reading]
    env = gym.make(ROWS[row].env_id, **kwargs)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    spec = RunSpec("gcsl", row, 0, steps=100, env_overrides=tuple(kwargs.items()))
    recorded = configuration(spec)
    assert all(recorded["env"][name] == plain(value) for name, value in kwargs.items())  # tuples as lists
    default = configuration_hash(configuration(RunSpec("gcsl", row, 0, steps=100)))
    assert (configuration_hash(recorded) == default) == (reading == "default")


def test_an_env_reading_reaches_training_evaluation_and_the_configuration(tmp_path, monkeypatch):
    reading = RunSpec("gcsl", "car_point_mass", 0, steps=200, eval_freq=100, eval_episodes=1, final_episodes=1,
                      env_overrides=(("brake", "stop"),))  # fmt: skip
    assert build_model(reading).env.get_attr("brake") == ["stop"]
    default = RunSpec("gcsl", "car_point_mass", 0, steps=200, eval_freq=100, eval_episodes=1, final_episodes=1)
    assert configuration(reading)["env"]["brake"] == "stop" and configuration(default)["env"]["brake"] == "reverse"
    assert configuration_hash(configuration(reading)) != configuration_hash(configuration(default))
    made = []
    evaluate = runs.evaluate

    def recording(model, env_id, episodes, seed, env_kwargs=None):
        made.append(env_kwargs)
        return evaluate(model, env_id, episodes, seed, env_kwargs)

    monkeypatch.setattr(runs, "evaluate", recording)
    run(reading, tmp_path)
    assert made == [{"brake": "stop"}] * 3  # two curve points and the final evaluation


def test_gcsl_draws_nearer_hindsight_goals_with_a_future_discount():
    from sb3_gcslnf import GCSL

    model = GCSL("MultiInputPolicy", "sb3_gcslnf/PointMass-v0", future_discount=0.9, random_episodes=2, seed=0)
    assert model.future_discount == 0.9
    with pytest.raises(ValueError, match="future_discount"):
        GCSL("MultiInputPolicy", "sb3_gcslnf/PointMass-v0", future_discount=1.5)


def test_the_obstacle_row_evaluates_500_episodes_by_route_and_its_curve_plays_the_first_of_them(tmp_path):
    from gcslnf_reproduction.evaluation import evaluate
    from gcslnf_reproduction.spec import CURVE_SEED, FINAL_SEED
    from sb3_gcslnf.algorithms import ALGORITHMS

    assert (RunSpec("gcsl", "obstacle", 0, 30_000).final_episodes, RunSpec("gcsl", "obstacle", 0, 1).curve_seed) == (
        500, FINAL_SEED)  # fmt: skip
    assert (RunSpec("gcsl", "four_room", 0, 1).final_episodes, RunSpec("gcsl", "four_room", 0, 1).curve_seed) == (
        100, CURVE_SEED)  # fmt: skip
    spec = RunSpec("gcsl", "obstacle", 0, steps=140, eval_freq=140, eval_episodes=4, final_episodes=30, keep_model=True)
    assert configuration(spec)["curve_seed"] == FINAL_SEED and configuration(spec)["final_episodes"] == 30
    final = run(spec, tmp_path)["final"]
    routes = ("free", "axis", "detour")
    assert sum(final[f"{route}/share"] for route in routes) == pytest.approx(1.0)
    by_route = sum(final[f"{route}/share"] * final[f"{route}/distance"] for route in routes if f"{route}/distance" in final)
    assert by_route == pytest.approx(final["distance"])
    model = ALGORITHMS["gcsl"].model_class.load(spec.result_file(tmp_path).with_suffix(".zip"))
    curve = json.loads(spec.result_file(tmp_path).read_text())["curve"]
    assert curve[-1]["distance"] == evaluate(model, ROWS["obstacle"].env_id, 4, FINAL_SEED)["distance"]

    main(["report", "--results", str(tmp_path), "--out", str(tmp_path / "report"), "--bounds", str(BOUNDS)])
    tables = (tmp_path / "report" / "tables.md").read_text()
    assert "### obstacle: the final distance by kind of episode" in tables
    assert f"| GCSL | {final['distance']:.3f} ± 0.000 (1) |" in tables
