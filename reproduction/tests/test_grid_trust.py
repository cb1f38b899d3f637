"""The grid's tables are never silently wrong: one configuration per cell, one writer per run, every bad input
refused before any work, damaged files named and set aside, and nothing left behind by a killed driver."""

from __future__ import annotations

import inspect
import json
import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from gcslnf_reproduction import grid as grid_module
from gcslnf_reproduction import ray_watchdog
from gcslnf_reproduction.__main__ import main
from gcslnf_reproduction.files import RunLock, RunLocked
from gcslnf_reproduction.grid import grid, pending, run_or_skip
from gcslnf_reproduction.identity import NEUTRAL_SETTINGS, cell_hash, configuration, configuration_hash, differences
from gcslnf_reproduction.migrate import adopt, migrate_file, move_to_reading
from gcslnf_reproduction.ray_watchdog import watch
from gcslnf_reproduction.report import load_grid, report
from gcslnf_reproduction.runs import finished_result, run
from gcslnf_reproduction.spec import RunSpec
from reproduction.tests.interrupted_runs import killed_after_the_first_checkpoint
from sb3_gcslnf import ALGORITHMS, GCSLNF, evaluate_final_distance
from sb3_gcslnf.common.checkpoints import (
    checkpoint_files,
    latest_checkpoint,
    load_latest_checkpoint,
    save_checkpoint,
    write_atomically,
)
from tests.algorithm_checks import POINT_MASS

TINY = dict(eval_freq=150, eval_episodes=2, final_episodes=3)


def tiny(seed: int = 0, steps: int = 300, **spec) -> RunSpec:
    return RunSpec("gcslnf", "point_mass", seed, steps, **{**TINY, **spec})


# ------------------------------------------------------------------ configuration identity


def test_a_result_of_another_configuration_is_stale_named_rerun_and_kept_beside_the_new_one(tmp_path):
    first = run(tiny(steps=300), tmp_path)
    longer = tiny(steps=450)
    todo, notes = pending([longer], tmp_path)
    assert todo == [longer] and notes[longer.name] == "stale: steps 300 -> 450"
    with pytest.warns(UserWarning, match=r"was stale: steps 300 -> 450; kept as point_mass__gcslnf__seed0\.\w+\.json"):
        second = run(longer, tmp_path)
    assert second["configuration"]["steps"] == 450 and [p["steps"] for p in second["curve"]] == [150, 300, 450]
    kept = tmp_path / "point_mass" / f"point_mass__gcslnf__seed0.{first['configuration_hash']}.json"
    assert json.loads(kept.read_text())["final"] == first["final"]
    assert pending([longer], tmp_path) == ([], {})


def test_a_changed_default_makes_an_old_result_stale_and_says_which(tmp_path):
    spec = tiny()
    old = configuration(spec)
    old["hyperparameters"]["train_freq"] = [1, "step"]  # as if it was run when the default was one update a step
    path = spec.result_file(tmp_path)
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps({"configuration": old, "configuration_hash": configuration_hash(old), "final": {"distance": 1},
                                "curve": []}))  # fmt: skip
    result, status = finished_result(spec, tmp_path, configuration_hash(configuration(spec)))
    assert result is None and status == "stale: train_freq [1, 'step'] -> [4, 'step']"


def test_the_hash_covers_what_changes_results_and_not_what_only_records():
    base = configuration(tiny())
    assert configuration_hash(base) == configuration_hash(configuration(tiny()))  # stable
    for path, value in [(("hyperparameters", "verbose"), 2), (("git_commit",), "abc"), (("variant",), "x")]:
        changed = json.loads(json.dumps(base))
        target = changed
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
        assert configuration_hash(changed) == configuration_hash(base), path
    assert base["distance"]["threshold"] == 5 and base["policy"]["net_arch"] == [400, 300]  # nested defaults resolved
    assert base["env"]["step_size"] == 0.05 and base["env"]["max_episode_steps"] == 50
    assert configuration(tiny(seed=1))["hyperparameters"]["seed"] == 1
    for other in (tiny(seed=1), tiny(eval_episodes=3), RunSpec("gcslnf", "point_mass", 0, 300, overrides=(("alpha", 0.1),))):
        assert configuration_hash(configuration(other)) != configuration_hash(base)
    assert differences(base, configuration(tiny(eval_episodes=3))) == ["eval_episodes 2 -> 3"]


def test_an_option_added_at_its_neutral_value_leaves_earlier_results_current(monkeypatch):
    base = configuration(tiny())
    added = json.loads(json.dumps(base))
    added["hyperparameters"]["new_option"] = False
    assert configuration_hash(added) != configuration_hash(base)
    monkeypatch.setitem(NEUTRAL_SETTINGS, "GCSL", {"hyperparameters.new_option": False})
    assert configuration_hash(added) != configuration_hash(base)  # another algorithm's option: no effect here
    monkeypatch.setitem(NEUTRAL_SETTINGS, "GCSLNF", {**NEUTRAL_SETTINGS["GCSLNF"], "hyperparameters.new_option": False})
    assert configuration_hash(added) == configuration_hash(base)
    added["hyperparameters"]["new_option"] = True  # its default moved away from the old behaviour
    assert configuration_hash(added) != configuration_hash(base)


def test_a_resume_with_another_spec_restarts_and_never_stitches(tmp_path, monkeypatch):
    killed_after_the_first_checkpoint(tiny(steps=600), tmp_path, monkeypatch)
    with pytest.warns(UserWarning, match=r"of another configuration \(steps 600 -> 300\): it is removed and the run restarts"):
        result = run(tiny(steps=300), tmp_path)
    assert result["resumed_at_steps"] == [] and [point["steps"] for point in result["curve"]] == [150, 300]


def test_the_report_puts_one_configuration_in_a_cell_and_lists_the_others_apart(tmp_path):
    run(tiny(seed=0, steps=300), tmp_path)
    run(tiny(seed=1, steps=300), tmp_path)
    other = run(tiny(seed=2, steps=450), tmp_path)
    loaded = load_grid(tmp_path)
    assert [r["configuration"]["seed"] for r in loaded.shown["point_mass", "gcslnf"]] == [0, 1]  # the most runs
    assert list(loaded.others["point_mass", "gcslnf"]) == [cell_hash(other["configuration"])]
    text = report(tmp_path, tmp_path / "out")
    assert "| point_mass (300 steps) | final distance | ours | " in text and " (2) |" in text  # 2 seeds, not 3
    assert f"| point_mass | gcslnf | {cell_hash(other['configuration'])} | 1 |" in text and "| steps 300 -> 450 |" in text


def test_the_report_marks_a_cell_whose_configuration_is_not_the_current_codes(tmp_path):
    result = run(tiny(), tmp_path)
    path = tiny().result_file(tmp_path)
    result["configuration"]["hyperparameters"]["alpha"] = 0.3
    result["configuration_hash"] = configuration_hash(result["configuration"])
    path.write_text(json.dumps(result))
    text = report(tmp_path, tmp_path / "out")
    assert " (1) † |" in text and "- point_mass / gcslnf: alpha 0.3 -> 0.2" in text
    summary = (tmp_path / "out" / "summary.md").read_text()  # the README's table marks it too
    line = next(line for line in summary.splitlines() if line.startswith("| point_mass |"))
    assert " (1) † |" in line and line.endswith(" † |")  # GCSL-NF's cell and the best column's, GCSL-NF here
    assert "†: a configuration that is not the current code's" in summary


def test_the_best_cell_is_of_the_current_codes_configurations_where_there_is_one(tmp_path):
    current = run(RunSpec("gcsl", "point_mass", 0, 300, **TINY), tmp_path)
    stale = run(tiny(), tmp_path)
    stale["configuration"]["hyperparameters"]["alpha"] = 0.3
    stale["configuration_hash"] = configuration_hash(stale["configuration"])
    stale["final"]["distance"] = current["final"]["distance"] / 2  # the lower mean, but another configuration
    tiny().result_file(tmp_path).write_text(json.dumps(stale))
    report(tmp_path, tmp_path / "out")
    summary = (tmp_path / "out" / "summary.md").read_text()
    line = next(line for line in summary.splitlines() if line.startswith("| point_mass |"))
    assert line.endswith(f"| GCSL {current['final']['distance']:.3f} |")
    tables = (tmp_path / "out" / "tables.md").read_text()
    line = next(line for line in tables.splitlines() if line.startswith("| point_mass (300 steps) |"))
    assert f"**{current['final']['distance']:.3f}" in line and line.count("**") == 2


def test_migration_keeps_recorded_values_and_gives_format_1_files_the_hash_of_their_configuration(tmp_path):
    result = run(tiny(), tmp_path)
    path = tiny().result_file(tmp_path)
    recorded = {key: result["configuration"][key] for key in ("algo", "row", "seed", "steps", "eval_freq", "eval_episodes",
                "final_episodes", "variant", "overrides", "keep_model", "env_id", "env_kwargs", "model_class",
                "hyperparameters")}  # fmt: skip
    format_1 = {key: value for key, value in result.items() if key not in ("format", "configuration_hash")}
    path.write_text(json.dumps({**format_1, "configuration": recorded}))
    assert finished_result(tiny(), tmp_path, result["configuration_hash"])[1].startswith("stale: written in result format 1")
    assert migrate_file(path).endswith("format 1 -> 2, current")
    migrated = json.loads(path.read_text())
    assert migrated["configuration_hash"] == result["configuration_hash"] and migrated["migrated"]["from_format"] == 1
    assert migrated["final"] == result["final"] and migrated["curve"] == result["curve"]
    recorded["hyperparameters"]["gamma"] = 0.9  # a recorded value that is not the current default
    path.write_text(json.dumps({**format_1, "configuration": recorded}))
    assert "stale (gamma 0.9 -> 0.98)" in migrate_file(path)


def test_a_variants_run_is_adopted_only_by_a_spec_of_the_same_configuration(tmp_path):
    variant = replace(tiny(), variant="alpha02", overrides=(("alpha", 0.2),))  # the default's value, given explicitly
    run(variant, tmp_path / "sweep")
    source = variant.result_file(tmp_path / "sweep")
    path = adopt(source, tiny(), tmp_path / "grid", why="alpha 0.2 is the default")
    assert finished_result(tiny(), tmp_path / "grid", configuration_hash(configuration(tiny())))[1] == "finished"
    adopted = json.loads(path.read_text())
    assert adopted["relabelled"] == {"from": str(source), "why": "alpha 0.2 is the default"}
    assert adopted["final"] == json.loads(source.read_text())["final"] and adopted["configuration"]["overrides"] == []
    with pytest.raises(ValueError, match=r"is not a run of point_mass__gcslnf__seed0: alpha 0\.2 -> 0\.3"):
        adopt(source, replace(tiny(), overrides=(("alpha", 0.3),)), tmp_path / "grid", why="no")


def test_a_run_that_reported_in_another_unit_is_adopted_with_that_metric_rescaled(tmp_path):
    """A LiDAR run of the half-side unit (position_unit=None) adopted by the registered reading (the side, 200)."""
    half = RunSpec("gcsl", "lidar", 0, 300, variant="half", env_overrides=(("position_unit", None),))
    recorded = configuration(half)
    source = half.result_file(tmp_path / "sweep")
    source.parent.mkdir(parents=True)
    final, curve = {"position_distance": 0.8, "orientation_distance": 1.5}, [{"steps": 150, "position_distance": 1.0}]
    source.write_text(json.dumps({"format": 2, "configuration": recorded, "configuration_hash": "x", "final": final,
                                  "curve": curve}))  # fmt: skip
    registered = RunSpec("gcsl", "lidar", 0, 300)
    adopted = json.loads(adopt(source, registered, tmp_path / "grid", why="the side became the unit").read_text())
    assert adopted["final"] == {"position_distance": 0.4, "orientation_distance": 1.5}
    assert adopted["curve"] == [{"steps": 150, "position_distance": 0.5}]
    assert adopted["relabelled"]["rescaled"] == {"position_distance": 0.5}
    assert adopted["configuration"]["env"]["position_unit"] == 200.0 and adopted["configuration"]["env_overrides"] == []
    assert adopted["configuration_hash"] == configuration_hash(configuration(registered))
    del recorded["env"]["position_unit"]  # a run from before the option: it reported in half-sides
    source.write_text(json.dumps({"format": 2, "configuration": recorded, "configuration_hash": "x", "final": final,
                                  "curve": curve}))  # fmt: skip
    unrecorded = json.loads(adopt(source, registered, tmp_path / "grid2", why="the side became the unit").read_text())
    assert unrecorded["final"]["position_distance"] == 0.4 and unrecorded["relabelled"]["rescaled"] == {
        "position_distance": 0.5
    }
    with pytest.raises(ValueError, match=r"not a run of lidar__gcsl__seed0: env\.start center"):  # not only a unit
        adopt(source, replace(registered, env_overrides=(("start", "uniform"),)), tmp_path / "grid", why="no")


# ------------------------------------------------------------------ one writer per run


def test_a_run_lock_admits_one_writer_and_names_the_holder(tmp_path):
    path = tmp_path / "run.lock"
    with RunLock(path), pytest.raises(RunLocked, match=rf"pid {os.getpid()} on host"):
        RunLock(path).acquire()
    assert not path.exists()
    with RunLock(path):  # free again
        assert json.loads(path.read_text())["pid"] == os.getpid()


def test_a_lock_of_a_killed_process_is_free(tmp_path):
    path = tmp_path / "run.lock"
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time\nfrom pathlib import Path\n"
                               "from gcslnf_reproduction.files import RunLock\n"
                               "RunLock(Path(sys.argv[1])).acquire(); print('held', flush=True); time.sleep(60)", str(path)],
                              stdout=subprocess.PIPE, text=True)  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(RunLocked, match=f"pid {holder.pid}"):
            RunLock(path).acquire()
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    with RunLock(path):
        pass


def test_a_locked_run_is_skipped_by_the_grid_not_trained_twice(tmp_path):
    spec = tiny()
    with RunLock(spec.lock_file(tmp_path)):
        assert "is being run by pid" in run_or_skip(spec, tmp_path)["skipped"]
    assert not spec.result_file(tmp_path).exists()


def test_atomic_writes_of_concurrent_writers_are_always_whole_to_readers(tmp_path):
    path, broken, stop = tmp_path / "result.json", [], threading.Event()
    write_atomically(path, json.dumps({"x": 0}))

    def writer(offset: int) -> None:
        for i in range(150):
            write_atomically(path, json.dumps({"x": list(range(offset + i, offset + i + 2000))}))

    def reader() -> None:
        while not stop.is_set():
            try:
                json.loads(path.read_text())
            except ValueError:
                broken.append(1)

    threads = [threading.Thread(target=writer, args=(k * 1000,)) for k in range(2)]
    watcher = threading.Thread(target=reader)
    watcher.start()
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    stop.set()
    watcher.join()
    assert not broken and not list(tmp_path.glob("*.tmp"))


def test_repeated_seeds_rows_and_algorithms_make_one_run_each():
    specs = grid(["gcslnf", "gcslnf"], ["point_mass", "point_mass"], [3, 3], 100)
    assert [spec.name for spec in specs] == ["point_mass__gcslnf__seed3"]


# ------------------------------------------------------------------ every argument checked before any work


@pytest.mark.parametrize(
    "arguments, message",
    [
        (["--steps", "-5"], "argument --steps: must be an integer >= 1, got -5"),
        (["--steps", "0"], "argument --steps: must be an integer >= 1, got 0"),
        (["--eval-freq", "0"], "argument --eval-freq: must be an integer >= 1, got 0"),
        (["--eval-freq", "-3"], "argument --eval-freq: must be an integer >= 1, got -3"),
        (["--final-episodes", "0"], "argument --final-episodes: must be an integer >= 1, got 0"),
        (["--eval-episodes", "x"], "argument --eval-episodes: must be an integer >= 1, got 'x'"),
        (["--seeds", "-1"], "argument --seeds: must be an integer >= 0, got -1"),
    ],
)
def test_run_refuses_bad_arguments_naming_them(arguments, message, tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["run", "--rows", "point_mass", "--algos", "gcslnf", "--results", str(tmp_path / "r"), *arguments])
    assert exit_.value.code == 2 and message in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_a_spec_refuses_values_that_cannot_run():
    for field, value in [("steps", 0), ("eval_freq", -1), ("final_episodes", 0), ("seed", -1), ("steps", 2.5)]:
        with pytest.raises(ValueError, match=f"{field} must be an integer"):
            RunSpec("gcslnf", "point_mass", **{"seed": 0, "steps": 10, field: value})
    with pytest.raises(ValueError, match="unknown row 'nowhere'"):
        RunSpec("gcslnf", "nowhere", 0, 10)


def test_a_choice_with_no_runs_says_which_algorithm_cannot_act_in_which_row(tmp_path, capsys):
    with pytest.raises(SystemExit, match=r"no runs: her_ddpg \(Box actions\) has no column in point_mass"):
        main(["run", "--algos", "her_ddpg", "--rows", "point_mass", "--results", str(tmp_path)])
    assert grid(["her_ddpg", "gcslnf"], ["point_mass"], [0], 10)[0].algo == "gcslnf"


def test_report_refuses_a_folder_that_does_not_exist_or_holds_no_results(tmp_path, capsys):
    for folder in (tmp_path / "mistyped", tmp_path):
        with pytest.raises(SystemExit) as exit_:
            main(["report", "--results", str(folder)])
        assert exit_.value.code == 2
    error = capsys.readouterr().err
    assert "is not a folder" in error and "holds no result files" in error and not (tmp_path / "mistyped").exists()


# ------------------------------------------------------------------ damaged files


def test_a_damaged_result_is_moved_aside_named_and_rerun(tmp_path):
    spec = tiny()
    path = spec.result_file(tmp_path)
    path.parent.mkdir(parents=True)
    path.write_text('{"configuration": {"algo": "gcslnf", "row"')  # cut short
    with pytest.warns(
        UserWarning, match=r"is damaged \(.*not valid JSON.*\): moved aside to point_mass__gcslnf__seed0\.json\.damaged-"
    ):
        todo, notes = pending([spec], tmp_path)
    assert todo == [spec] and notes[spec.name].startswith("damaged: ") and not path.exists()
    assert len(list(path.parent.glob("*.damaged-*"))) == 1


def test_the_report_names_files_it_cannot_read_instead_of_failing(tmp_path):
    run(tiny(), tmp_path)
    (tmp_path / "point_mass" / "notes.json").write_text('{"what": "not a result"}')
    (tmp_path / "point_mass" / "cut.json").write_text('{"final": ')
    with pytest.warns(UserWarning, match="not in the report"):
        text = report(tmp_path, tmp_path / "out")
    assert "2 file(s) under" in text and "notes.json is not a result file: it lacks configuration" in text
    assert "cut.json is not valid JSON" in text and "| point_mass (300 steps) |" in text


def test_a_damaged_grid_checkpoint_falls_back_to_the_one_before_with_a_warning(tmp_path):
    model = GCSLNF("MultiInputPolicy", POINT_MASS, batch_size=16, seed=0)
    for steps in (120, 240):
        model.learn(120, reset_num_timesteps=False)
        save_checkpoint(model, tmp_path, {"steps": steps})
    newest = checkpoint_files(tmp_path, 240)["progress"]
    newest.write_text('{"steps": ')
    with pytest.warns(
        UserWarning, match=r"skipped the checkpoint at 240 steps .* rl_model_progress_240_steps\.json is damaged"
    ):
        found = latest_checkpoint(GCSLNF, tmp_path, gym.make(POINT_MASS), with_progress=True)
    assert found is not None and found.steps == 120 and found.progress == {"steps": 120}


def test_a_run_whose_checkpoints_are_all_damaged_restarts_with_a_warning(tmp_path, monkeypatch):
    killed_after_the_first_checkpoint(tiny(), tmp_path, monkeypatch)
    for buffer in tiny().checkpoint_folder(tmp_path).glob("*replay_buffer*"):
        buffer.unlink()
    with pytest.warns(UserWarning, match=r"holds no whole checkpoint: point_mass__gcslnf__seed0 restarts"):
        result = run(tiny(), tmp_path)
    assert result["resumed_at_steps"] == [] and [point["steps"] for point in result["curve"]] == [150, 300]


def test_loading_a_checkpoint_into_an_env_of_other_spaces_raises_instead_of_finding_none(tmp_path):
    model = GCSLNF("MultiInputPolicy", POINT_MASS, batch_size=16, seed=0).learn(120)
    save_checkpoint(model, tmp_path, {"steps": 120})
    with pytest.raises(ValueError, match="spaces do not match"):
        load_latest_checkpoint(GCSLNF, tmp_path, gym.make("sb3_gcslnf/Pusher-v0"))


# ------------------------------------------------------------------ works from anywhere


def test_report_works_from_any_folder_with_the_packaged_bounds(tmp_path, monkeypatch):
    run(tiny(), tmp_path / "results")
    monkeypatch.chdir(tmp_path)
    main(["report", "--results", "results"])
    assert "| point_mass (300 steps) |" in (tmp_path / "tables.md").read_text()


# ------------------------------------------------------------------ Ray leaves nothing behind

DRIVER = """
import subprocess, sys, time
child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)", "ray::FakeAgent"])
print(child.pid, flush=True)
time.sleep(120)
"""


def test_the_watchdog_stops_the_ray_processes_of_a_killed_driver():
    driver = subprocess.Popen([sys.executable, "-c", DRIVER], stdout=subprocess.PIPE, text=True)
    agent = int(driver.stdout.readline())
    watcher = threading.Thread(target=watch, args=(driver.pid,))
    watcher.start()
    time.sleep(1.5)  # the watchdog has seen the agent
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    watcher.join(timeout=30)
    assert not watcher.is_alive()
    deadline = time.monotonic() + 10
    while not _ended(agent) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _ended(agent)


def _ended(pid: int) -> bool:
    """Whether ``pid`` is gone, or a zombie waiting for its new parent to reap it."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


class _RaySlowToStart:
    """Stands in for ``ray``: its first ``failures`` starts time out as Ray's do on a loaded machine."""

    def __init__(self, failures: int, error: str = "The current node timed out during startup. This could happen"):
        self.failures, self.error, self.starts, self.shutdowns = failures, error, 0, 0

    def init(self, **kwargs):
        self.starts += 1
        if self.starts <= self.failures:
            raise Exception(self.error)

    def shutdown(self):
        self.shutdowns += 1


def _embed(ray: _RaySlowToStart, monkeypatch: pytest.MonkeyPatch) -> None:
    """``start_ray`` with ``ray`` in place of Ray, no watchdog process, and no cluster address."""
    monkeypatch.setattr(grid_module, "require", lambda *_: ray)
    monkeypatch.setattr(ray_watchdog, "start_watchdog", lambda: "watchdog")
    monkeypatch.delenv("RAY_ADDRESS", raising=False)


@pytest.mark.parametrize("failures", [1, 2])
def test_an_embedded_ray_that_times_out_while_starting_is_started_again(monkeypatch, failures):
    ray = _RaySlowToStart(failures)
    _embed(ray, monkeypatch)
    assert grid_module.start_ray(None) == "watchdog"
    assert (ray.starts, ray.shutdowns) == (failures + 1, failures)


@pytest.mark.parametrize(
    "ray, starts",
    [(_RaySlowToStart(grid_module.RAY_START_TRIES), grid_module.RAY_START_TRIES), (_RaySlowToStart(1, "no such option"), 1)],
)
def test_ray_start_gives_up_after_its_tries_and_at_once_on_any_other_error(monkeypatch, ray, starts):
    _embed(ray, monkeypatch)
    with pytest.raises(Exception, match=ray.error):
        grid_module.start_ray(None)
    assert ray.starts == starts


@pytest.mark.slow
def test_a_tiny_grid_runs_on_a_local_ray_cluster_through_address(tmp_path):
    port = 6391
    # ``--block`` keeps the cluster's processes under this one, in a session of its own: stopping that session stops
    # this cluster only (``ray stop`` would stop every Ray on the machine, other grids included)
    cluster = subprocess.Popen(["ray", "start", "--head", "--block", "--node-ip-address", "127.0.0.1", "--port", str(port),
                                "--num-cpus", "1", "--include-dashboard", "false", "--disable-usage-stats"],
                               start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    try:
        time.sleep(10)  # the head node starts
        main(["run", "--algos", "gcslnf", "--rows", "point_mass", "--seeds", "0", "1", "--steps", "300",
              "--eval-freq", "150", "--eval-episodes", "2", "--final-episodes", "3", "--results", str(tmp_path),
              "--address", f"127.0.0.1:{port}"])  # fmt: skip
    finally:
        os.killpg(cluster.pid, signal.SIGTERM)
        cluster.wait(timeout=60)
    assert sorted(path.name for path in tmp_path.glob("point_mass/*.json")) == [
        "point_mass__gcslnf__seed0.json",
        "point_mass__gcslnf__seed1.json",
    ]


# ------------------------------------------------------------------ the API's inputs


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_every_algorithm_refuses_out_of_range_or_mistyped_arguments_naming_them(name):
    entry = ALGORITHMS[name]
    env_id = POINT_MASS if entry.supports(gym.make(POINT_MASS).action_space) else "sb3_gcslnf/CarPointMass-v0"
    accepted = inspect.signature(entry.model_class.__init__).parameters
    for argument, value in [("batch_size", 0), ("batch_size", -1), ("gamma", 1.5), ("gamma", "0.9"), ("learning_rate", 0)]:
        if argument not in accepted:  # ContrastiveRL has no gamma
            continue
        with pytest.raises(ValueError, match=rf"{argument} must be"):
            entry.make(gym.make(env_id, **entry.env_kwargs), **{argument: value})


def test_the_package_algorithms_check_their_own_arguments():
    for name, argument, value in [("gcslnf", "alpha", -1), ("her_a2c", "importance_clip", -1),
                                  ("wgcsl", "max_percentile", 101), ("gcsl", "random_episodes", -1),
                                  ("crl", "logsumexp_coef", -0.5)]:  # fmt: skip
        with pytest.raises(ValueError, match=rf"{argument} must be"):
            ALGORITHMS[name].make(gym.make(POINT_MASS), **{argument: value})


class NaNAfter(gym.Wrapper):
    """Observations turn NaN after ``steps`` steps."""

    def __init__(self, env: gym.Env, steps: int):
        super().__init__(env)
        self.steps, self.count = steps, 0

    def step(self, action):
        observation, *rest = self.env.step(action)
        self.count += 1
        if self.count > self.steps:
            observation = {**observation, "observation": np.full_like(observation["observation"], np.nan)}
        return observation, *rest

    def compute_reward(self, *args):
        return self.env.unwrapped.compute_reward(*args)


@pytest.mark.parametrize("name", ["her_dqn", "her_dqn_tuned"])
def test_the_her_baselines_refuse_nan_observations(name):
    model = ALGORITHMS[name].make(NaNAfter(gym.make(POINT_MASS, reward_type="l2"), 30))
    with pytest.raises(ValueError, match="found nan in observations"):
        model.learn(200)


def test_predict_checks_the_shape_of_every_key_and_the_batch_sizes():
    model = GCSLNF("MultiInputPolicy", POINT_MASS)
    observation = {key: np.zeros(2, np.float32) for key in ("observation", "achieved_goal", "desired_goal")}
    with pytest.raises(ValueError, match=r"observation key 'desired_goal' has shape \(3,\); expected \(2,\)"):
        model.predict({**observation, "desired_goal": np.zeros(3)})
    batch = {key: np.zeros((4, 2), np.float32) for key in observation}
    with pytest.raises(ValueError, match="different batch sizes: achieved_goal 4, desired_goal 3, observation 4"):
        model.predict({**batch, "desired_goal": np.zeros((3, 2))})
    assert model.predict(batch)[0].shape == (4,)


@pytest.mark.parametrize("env_id", ["sb3_gcslnf/CarPointMass-v0", "sb3_gcslnf/CarFourRoom-v0", "sb3_gcslnf/FetchReach-v0"])
def test_box_envs_refuse_non_numeric_actions_naming_env_and_action(env_id):
    env = gym.make(env_id)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"Env: action must be numbers of shape \(4,\), got 'abc'"):
        env.step("abc")


def test_the_final_distance_repeats_for_a_seed():
    model = GCSLNF("MultiInputPolicy", POINT_MASS, seed=0)
    env = gym.make(POINT_MASS)
    first, second = (evaluate_final_distance(model, env, n_episodes=4, seed=7)["distance"] for _ in range(2))
    np.testing.assert_array_equal(first, second)
    with pytest.raises(ValueError, match="n_episodes must be an integer >= 1, got 0"):
        evaluate_final_distance(model, env, n_episodes=0)


def test_every_committed_grid_result_holds_the_current_codes_configuration():
    """A change that moves a hash by accident (a new option not registered in NEUTRAL_SETTINGS) shows here, before
    it silently makes the committed grid stale; a default changed on purpose lists its rows until their runs are
    rerun or set aside (``keep_stale``)."""
    results = Path(__file__).parents[1] / "grid" / "results"
    stale = []
    for path in sorted(results.glob("*/*__seed0.json")):
        result = json.loads(path.read_text())
        current = configuration(RunSpec.of(result["configuration"]))
        if configuration_hash(current) != result["configuration_hash"]:
            stale.append(f"{path.name}: {'; '.join(differences(result['configuration'], current))}")
    assert not stale


def test_the_zoo_checks_a_yml_files_values_and_refuses_an_empty_one(tmp_path):
    from sb3_gcslnf.zoo.launcher import zoo_arguments

    bad = tmp_path / "bad.yml"
    bad.write_text("sb3_gcslnf/PointMass-v0:\n  gamma: 3\n  batch_size: -5\n")
    for algo in ("gcslnf", "her_dqn"):  # the package's and SB3's classes alike
        with pytest.raises(SystemExit, match=r"bad\.yml \[sb3_gcslnf/PointMass-v0\]: gamma must be in \[0, 1\], got 3"):
            zoo_arguments("train", ["--algo", algo, "--env", "sb3_gcslnf/PointMass-v0", "-conf", str(bad)])
    empty = tmp_path / "empty.yml"
    empty.write_text("")
    with pytest.raises(SystemExit, match="holds no settings"):
        zoo_arguments("train", ["--algo", "gcslnf", "--env", "sb3_gcslnf/PointMass-v0", "-conf", str(empty)])
    with pytest.raises(SystemExit, match="has no entry for --env sb3_gcslnf/FourRoom-v0"):
        zoo_arguments("train", ["--algo", "gcslnf", "--env", "sb3_gcslnf/FourRoom-v0", "-conf", str(bad)])


def _pusher_result(folder: Path, variant: str, env_overrides: dict, drop: str | None = None) -> Path:
    """A finished GCSL pusher run of an env reading, as the sweep writes it; ``drop``: an env argument it did not
    record (one added to the env after the run)."""
    spec = RunSpec("gcsl", "pusher", 0, 300, variant=variant, env_overrides=tuple(env_overrides.items()))
    recorded = configuration(spec)
    recorded["env"] = {key: value for key, value in recorded["env"].items() if key != drop}
    path = spec.result_file(folder)
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps({"format": 2, "configuration": recorded, "configuration_hash": "x",
                                "final": {"puck_distance": 0.4}, "curve": []}))  # fmt: skip
    return path


def test_a_changed_env_default_moves_the_runs_of_a_reading_to_its_new_name(tmp_path):
    source = _pusher_result(tmp_path, "", {}, drop="goal_region")  # the registered env, before goal_region existed
    with pytest.raises(ValueError, match=r"not a run of the reading 'ee_body': ee_size 0\.0 -> 0\.05"):  # recorded
        move_to_reading(source, "ee_body", {"ee_size": 0.05}, why="no")
    path = move_to_reading(source, "goal_inside", {"goal_region": None}, why="the goal map became the default")
    assert not source.exists() and path.name == "pusher__gcsl-goal_inside__seed0.json"
    moved = json.loads(path.read_text())
    assert moved["configuration"]["env"]["goal_region"] is None  # the unrecorded argument, as the reading names it
    assert moved["configuration"]["env_overrides"] == [["goal_region", None]] and moved["final"] == {"puck_distance": 0.4}
    assert moved["configuration_hash"] == configuration_hash(moved["configuration"])
    assert moved["relabelled"]["why"] == "the goal map became the default"
    other = _pusher_result(tmp_path / "other", "goal_map", {"goal_region": "map"})
    (tmp_path / "other" / "pusher" / "pusher__gcsl-goal_inside__seed0.json").write_text("{}")
    with pytest.raises(ValueError, match="holds another run"):
        move_to_reading(other, "goal_inside", {"goal_region": "map"}, why="no")
