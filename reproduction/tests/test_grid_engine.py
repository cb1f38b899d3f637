"""The grid survives its parts: locks, atomic writes, damaged result files and checkpoints, bad arguments, names
that would reach another folder, the report and migration from any folder, Ray's start, a crashed worker and a
killed driver."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time

import gymnasium as gym
import pytest

from gcslnf_reproduction import grid as grid_module
from gcslnf_reproduction.__main__ import main
from gcslnf_reproduction.files import RunLock, RunLocked, remove_stale_locks, write_atomically
from gcslnf_reproduction.grid import grid, pending, run_or_skip
from gcslnf_reproduction.paths import OutsideResults
from gcslnf_reproduction.ray_watchdog import watch
from gcslnf_reproduction.report import report
from gcslnf_reproduction.runs import run
from gcslnf_reproduction.spec import RunSpec
from reproduction.tests import grid_runs
from reproduction.tests.grid_runs import RaySlowToStart, fabricated, killed_after_the_first_checkpoint, tiny
from sb3_gcslnf import GCSLNF
from sb3_gcslnf.common.checkpoints import checkpoint_files, latest_checkpoint, load_latest_checkpoint, save_checkpoint
from tests.algorithm_checks import POINT_MASS


def test_a_run_lock_admits_one_writer_names_the_holder_and_the_locks_of_gone_holders_are_removed(tmp_path):
    path = tmp_path / "locks" / "run.lock"
    with RunLock(path), pytest.raises(RunLocked, match=rf"pid {os.getpid()} on host"):
        RunLock(path).acquire()
    assert not path.exists()
    (tmp_path / "locks" / "gone.lock").write_text('{"pid": 1}')  # what a killed run leaves: a file no process holds
    with RunLock(path):  # free again
        assert json.loads(path.read_text())["pid"] == os.getpid()
        assert remove_stale_locks(path.parent) == ["gone"] and [file.name for file in path.parent.iterdir()] == ["run.lock"]
    assert remove_stale_locks(path.parent) == [] and not path.parent.exists()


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


def test_a_locked_run_is_skipped_by_the_grid_not_trained_twice_and_a_run_leaves_no_lock_folder(tmp_path):
    spec = tiny()
    with RunLock(spec.lock_file(tmp_path)):
        assert "is being run by pid" in run_or_skip(spec, tmp_path)["skipped"]
    assert not spec.result_file(tmp_path).exists()
    run(spec, fabricated(spec, tmp_path).parents[1])  # finished: read back under its lock
    assert not (tmp_path / ".locks").exists()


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
    for thread in (watcher, *threads):
        thread.start()
    for thread in threads:
        thread.join()
    stop.set()
    watcher.join()
    assert not broken and not list(tmp_path.glob("*.tmp"))


def test_repeated_seeds_rows_and_algorithms_make_one_run_each():
    specs = grid(["gcslnf", "gcslnf"], ["point_mass", "point_mass"], [3, 3], 100)
    assert [spec.name for spec in specs] == ["point_mass__gcslnf__seed3"]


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
        (["--seeds", "4294967296"], "argument --seeds: must be an integer < 4294967296 (numpy's seed range), got 4294967296"),
    ],
)
def test_run_refuses_bad_arguments_naming_them(arguments, message, tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["run", "--rows", "point_mass", "--algos", "gcslnf", "--results", str(tmp_path / "r"), *arguments])
    assert exit_.value.code == 2 and message in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_a_spec_refuses_values_that_cannot_run():
    refused = [("steps", 0), ("eval_freq", -1), ("final_episodes", 0), ("seed", -1), ("seed", 2**32), ("steps", 2.5)]
    for field, value in refused:
        with pytest.raises(ValueError, match=f"{field} must be an integer"):
            RunSpec("gcslnf", "point_mass", **{"seed": 0, "steps": 10, field: value})
    for field, value, said in [("variant", "../../../../victim", "variant '../../../../victim' is not a name"),
                               ("variant", ".hidden", "variant '.hidden' is not a name"),
                               ("overrides", (("../x", 1),), "names are identifiers, got ('../x', 1)")]:  # fmt: skip
        with pytest.raises(ValueError, match=re.escape(said)):
            tiny(**{field: value})
    with pytest.raises(ValueError, match="unknown row 'nowhere'"):
        RunSpec("gcslnf", "nowhere", 0, 10)


def test_a_choice_with_no_runs_says_which_algorithm_cannot_act_in_which_row(tmp_path, capsys):
    with pytest.raises(SystemExit, match=r"no runs: her_ddpg \(Box actions\) has no column in point_mass"):
        main(["run", "--algos", "her_ddpg", "--rows", "point_mass", "--results", str(tmp_path)])
    assert grid(["her_ddpg", "gcslnf"], ["point_mass"], [0], 10)[0].algo == "gcslnf"


def test_report_and_migrate_refuse_a_folder_without_results_given_or_by_default(tmp_path, monkeypatch, capsys):
    (tmp_path / "notes" / "sub").mkdir(parents=True)
    (tmp_path / "notes" / "sub" / "a.json").write_text('{"what": "not a result"}')
    (tmp_path / "tables.md").write_text("the former tables")
    monkeypatch.chdir(tmp_path)
    for argv in (["report", "--results", "mistyped"], ["report", "--results", "."], ["report", "--results", "notes"],
                 ["report"], ["migrate"], ["migrate", "--results", "notes"]):  # fmt: skip
        with pytest.raises(SystemExit) as exit_:
            main(argv)
        assert exit_.value.code == 2, argv
    error = capsys.readouterr().err
    assert "is not a folder" in error and "holds no result files" in error and "notes holds no result file of the" in error
    assert "argument --results (default reproduction/grid/results, under the current folder" in error
    assert (tmp_path / "tables.md").read_text() == "the former tables" and not (tmp_path / "reproduction").exists()


def test_a_checkpoint_folder_that_resolves_outside_the_results_is_refused_before_any_work(tmp_path):
    (victim := tmp_path / "victim" / tiny().name).mkdir(parents=True)
    (victim / "keep.txt").write_text("mine")
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / ".checkpoints").symlink_to(tmp_path / "victim")
    with pytest.raises(OutsideResults, match=r"\.checkpoints/point_mass__gcslnf__seed0 resolves to .*, outside the results"):
        run(tiny(), tmp_path / "results")
    assert (victim / "keep.txt").read_text() == "mine"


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


def test_report_works_from_any_folder_with_the_packaged_bounds(tmp_path, monkeypatch):
    run(tiny(), tmp_path / "results")
    monkeypatch.chdir(tmp_path)
    main(["report", "--results", "results"])
    assert "| point_mass (300 steps) |" in (tmp_path / "tables.md").read_text()


def test_the_watchdog_stops_the_ray_processes_of_a_killed_driver():
    driver = subprocess.Popen([sys.executable, "-c", grid_runs.DRIVER], stdout=subprocess.PIPE, text=True)
    agent = int(driver.stdout.readline())
    watcher = threading.Thread(target=watch, args=(driver.pid,))
    watcher.start()
    time.sleep(1.5)  # the watchdog has seen the agent
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    watcher.join(timeout=30)
    assert not watcher.is_alive()
    deadline = time.monotonic() + 10
    while not grid_runs.ended(agent) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert grid_runs.ended(agent)


@pytest.mark.parametrize("failures", [1, 2])
def test_an_embedded_ray_that_times_out_while_starting_is_started_again(monkeypatch, failures):
    ray = RaySlowToStart(failures)
    grid_runs.embed(ray, monkeypatch)
    assert grid_module.start_ray(None) == "watchdog"
    assert (ray.starts, ray.shutdowns) == (failures + 1, failures)


@pytest.mark.parametrize(
    "ray, starts",
    [(RaySlowToStart(grid_module.RAY_START_TRIES), grid_module.RAY_START_TRIES), (RaySlowToStart(1, "no such option"), 1)],
)
def test_ray_start_gives_up_after_its_tries_and_at_once_on_any_other_error(monkeypatch, ray, starts):
    grid_runs.embed(ray, monkeypatch)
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


def test_a_runs_warnings_reach_the_user_and_a_crashed_or_failed_run_or_a_dead_address_is_named(tmp_path, capsys):
    started = time.monotonic()
    with pytest.raises(SystemExit, match=r"run: no Ray cluster answers at 127\.0\.0\.1:1 \("):
        main(["run", "--rows", "point_mass", "--results", str(tmp_path / "r"), "--address", "127.0.0.1:1"])
    assert time.monotonic() - started < 10 and not (tmp_path / "r").exists()  # Ray itself tries it for minutes
    task = grid_runs.crashing_task(tmp_path / "crashed")
    done = {spec.seed: result for spec, result in grid_module.run_on_ray([tiny(s) for s in range(4)], tmp_path, task=task)}
    assert done[0] == done[1] == {"final": {"distance": 0.5}}  # seed 1's worker died once: run again
    assert done[2] == {"failed": "its Ray worker died on both tries (WorkerCrashedError)"}
    assert done[3] == {"failed": "ValueError: a bad run"}
    error = capsys.readouterr().err
    assert "point_mass__gcslnf__seed0: UserWarning: rl_model_progress_150_steps.json is damaged (cut short)" in error
    assert "point_mass__gcslnf__seed3 failed:\nTraceback" in error
