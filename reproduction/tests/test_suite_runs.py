"""The standard-suite benchmark's runs (``gcslnf_reproduction.suite``): a column built from its rl-zoo3 entry, its curve
at every evaluation point, and a run killed after a checkpoint that continues from it to the same budget."""

from __future__ import annotations

import json

import pytest

from gcslnf_reproduction import suite
from sb3_gcslnf.zoo import register_with_zoo
from sb3_gcslnf.zoo.suite import register_env

pytest.importorskip("gymnasium_robotics")
TASK = "FetchReach-v4"


@pytest.fixture(autouse=True)
def small(monkeypatch):
    """Evaluations every 400 env steps of 2 episodes, checkpoints every 800; the variant "small" gives a buffer of 5000
    (SB3's HerReplayBuffer takes seconds to allocate its default 1e6)."""
    for name, value in {"EVAL_FREQ": 400, "CURVE_EPISODES": 2, "FINAL_EPISODES": 2, "CHECKPOINT_FREQ": 800}.items():
        monkeypatch.setattr(suite, name, value)
    monkeypatch.setitem(suite.VARIANTS, "small", lambda _: {"buffer_size": 5_000})
    register_with_zoo()
    register_env(TASK)


def test_the_budgets_are_the_zoos_but_where_the_benchmark_states_its_own():
    assert suite.budget("FetchReach-v4", "her_sac") == 20_000 and suite.budget("PointMaze_UMaze-v3", "gcslnf") == 90_000
    assert suite.budget("PointMaze_Medium-v3", "gcsl") == 100_000


def test_a_killed_run_continues_from_its_checkpoint_to_its_budget(tmp_path, monkeypatch):
    step = suite.CurveAndCheckpoint._on_step

    def killed_at_1000(callback):
        if callback.model.num_timesteps == 1000:
            raise KeyboardInterrupt
        return step(callback)

    monkeypatch.setattr(suite.CurveAndCheckpoint, "_on_step", killed_at_1000)
    with pytest.raises(KeyboardInterrupt):
        suite.run(TASK, "her_sac", 0, tmp_path, steps=1200, variant="small")
    checkpoints = tmp_path / ".checkpoints" / f"{TASK}__her_sac__small__seed0"
    assert (checkpoints / "rl_model_800_steps.zip").exists()
    assert (checkpoints / "rl_model_vecnormalize_800_steps.pkl").exists()  # the entry trains through VecNormalize
    monkeypatch.setattr(suite.CurveAndCheckpoint, "_on_step", step)
    record = json.loads(suite.run(TASK, "her_sac", 0, tmp_path, steps=1200, variant="small").read_text())
    assert [point["steps"] for point in record["curve"]] == [0, 400, 800, 1200]
    assert record["steps"] == 1200 and len(record["final"]["distances"]) == 2 and record["cpu_seconds"] > 0
    assert not checkpoints.exists()  # removed once the result is written


def test_a_finished_run_is_not_run_again(tmp_path):
    first = suite.run(TASK, "gcsl", 0, tmp_path, steps=400, variant="small")
    written = first.read_text()
    assert suite.run(TASK, "gcsl", 0, tmp_path, steps=400, variant="small") == first and first.read_text() == written


def test_a_variant_replaces_the_entrys_settings_and_names_its_file(tmp_path):
    model = suite.zoo_model(TASK, "gcslnf", 0, tmp_path, {**suite.VARIANTS["horizon_gamma"](300), "buffer_size": 5_000})
    assert model.gamma == pytest.approx(1 - 1 / 300) and model.policy.random_negatives == 0
    out = suite.run(TASK, "gcslnf", 0, tmp_path, steps=100, variant="every_step")
    record = json.loads(out.read_text())
    assert out.name == "gcslnf__every_step__seed0.json" and record["overrides"] == "{'train_freq': 1}"
    with pytest.raises(ValueError, match="unknown variant 'fast'"):
        suite.run(TASK, "gcslnf", 0, tmp_path, variant="fast")
