"""A result is trusted only as what it is: the configuration hash covers what changes results, a stale result is
named and rerun, the report shows one configuration per cell and one run per seed (copies and variants not counted),
a malformed result or checkpoint is damaged and named, migration keeps recorded values and refuses unknown formats,
and the committed grid holds the current code's configurations."""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path

import pytest

from gcslnf_reproduction.__main__ import main
from gcslnf_reproduction.grid import pending
from gcslnf_reproduction.identity import NEUTRAL_SETTINGS, cell_hash, configuration, configuration_hash, differences
from gcslnf_reproduction.migrate import adopt, migrate_file, move_to_reading
from gcslnf_reproduction.report import load_grid, load_results, report
from gcslnf_reproduction.report.loading import NothingToReport
from gcslnf_reproduction.runs import finished_result, run
from gcslnf_reproduction.spec import RunSpec
from reproduction.tests.grid_runs import TINY, fabricated, killed_after_the_first_checkpoint, killed_at_point, tiny
from sb3_gcslnf.common.checkpoints import checkpoint_files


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
    assert "| point_mass (300 steps) | final distance | 1.098 / 1.061 | ours | " in text
    assert re.search(r" \(2\)( ∅)? \|", text)  # 2 seeds, not 3
    assert f"| point_mass | gcslnf | {cell_hash(other['configuration'])} | 1 |" in text and "| steps 300 -> 450 |" in text


def test_a_configuration_run_again_after_another_counts_once_in_its_cell_as_any_copy_does(tmp_path):
    first = run(tiny(), tmp_path)
    run(tiny(steps=450), tmp_path)
    with pytest.warns(UserWarning, match="kept as"):
        run(tiny(), tmp_path)  # A -> B -> A: the first A is kept as <name>.<its hash>.json beside the second
    (tmp_path / "point_mass" / "backup.json").write_text(tiny().result_file(tmp_path).read_text())
    loaded, own = load_grid(tmp_path), str(tiny().result_file(tmp_path))
    assert len(loaded.shown["point_mass", "gcslnf"]) == 1 and list(loaded.copies.values()) == [own, own]
    kept = f"{tiny().name}.{first['configuration_hash']}.json"  # the first A, kept when B ran
    assert sorted(Path(copy).name for copy in loaded.copies) == ["backup.json", kept]
    text = report(tmp_path, tmp_path / "out")
    line = next(line for line in text.splitlines() if line.startswith("| point_mass (300 steps) |"))
    assert " (1)" in line and " (2)" not in line and "(2 copies of a run counted once)" in text


def test_a_result_without_its_rows_metrics_is_damaged_not_finished_and_unread(tmp_path):
    path = fabricated(tiny(), tmp_path, final={"is_success": 0.0})
    fabricated(tiny(seed=1), tmp_path)
    damage = f"{path} is damaged: its final evaluation lacks its row's distance"
    with pytest.warns(UserWarning, match="not in the report"):
        assert damage in report(tmp_path, tmp_path / "out")
    with pytest.warns(UserWarning, match="moved aside"):
        assert pending([tiny()], tmp_path)[1][tiny().name] == f"damaged: {damage}"


def test_variant_runs_are_not_counted_by_the_tables_and_said_left_out(tmp_path, capsys):
    fabricated(replace(tiny(steps=450), variant="batch512", overrides=(("batch_size", 512),)), tmp_path)
    with pytest.raises(NothingToReport, match=rf"{tmp_path} holds no run that the tables show .*gcslnf-batch512"):
        report(tmp_path, tmp_path / "out")
    with pytest.raises(SystemExit) as exit_:
        main(["report", "--results", str(tmp_path), "--out", str(tmp_path / "out")])
    assert exit_.value.code == 2 and "holds no run that the tables show" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()  # no table replaced by an empty one
    fabricated(tiny(), tmp_path)
    text = report(tmp_path, tmp_path / "out")
    assert "from 1 result files (1 run of no column of the tables left out (gcslnf-batch512))." in text
    assert "| point_mass (300 steps) |" in text and ("point_mass", "gcslnf-batch512") in load_results(tmp_path)


MALFORMED = [("configuration", None), ("configuration.seed", "0"), ("configuration.hyperparameters", []), ("format", 3),
             ("configuration_hash", "a/b"), ("final", {"distance": "far"}), ("curve", [{"distance": 1}]), ("versions", None),
             ("format", "2")]  # fmt: skip


@pytest.mark.parametrize("key, value", MALFORMED)
def test_a_malformed_result_is_damaged_naming_its_file_for_the_report_migrate_and_run(tmp_path, key, value):
    fabricated(tiny(seed=1), tmp_path)
    path = fabricated(tiny(), tmp_path)
    result, (*parent, last) = json.loads(path.read_text()), key.split(".")
    (result[parent[0]] if parent else result)[last] = value
    path.write_text(before := json.dumps(result))
    with pytest.warns(UserWarning, match="not in the report"):
        assert f"{path} is damaged: " in report(tmp_path, tmp_path / "out")
    assert migrate_file(path).startswith(f"{path}: not migrated, {path} is damaged: ") and path.read_text() == before
    with pytest.warns(UserWarning, match="moved aside"):
        assert pending([tiny()], tmp_path)[1][tiny().name].startswith(f"damaged: {path} is damaged: ")


def test_a_foreign_progress_file_moves_aside_and_the_checkpoint_before_it_resumes(tmp_path, monkeypatch):
    spec = tiny(steps=450)
    killed_at_point(spec, tmp_path, monkeypatch, point=3)  # checkpoints at 150 and 300 steps
    checkpoint_files(spec.checkpoint_folder(tmp_path), 300)["progress"].write_text("{}")
    with pytest.warns(UserWarning, match=r"progress_300_steps\.json is damaged \(not a grid run's progress") as said:
        result = run(spec, tmp_path)
    assert result["resumed_at_steps"] == [150] and [point["steps"] for point in result["curve"]] == [150, 300, 450]
    assert f"{spec.name} resumes from its checkpoint at 150 of 450 steps" in [str(w.message) for w in said]


def test_the_report_marks_a_cell_whose_configuration_is_not_the_current_codes(tmp_path):
    result = run(tiny(), tmp_path)
    path = tiny().result_file(tmp_path)
    result["configuration"]["hyperparameters"]["alpha"] = 0.3
    result["configuration_hash"] = configuration_hash(result["configuration"])
    path.write_text(json.dumps(result))
    text = report(tmp_path, tmp_path / "out")
    assert re.search(r" \(1\)( ∅)? † \|", text) and "- point_mass / gcslnf: alpha 0.3 -> 0.2" in text  # ∅: not learned
    summary = (tmp_path / "out" / "summary.md").read_text()  # the README's table marks it too
    line = next(line for line in summary.splitlines() if line.startswith("| point_mass |"))
    here, _, best, _ = line.split(" | ")[2:6]
    assert here.endswith("†") and best.startswith("GCSL-NF") and best.endswith("†")  # GCSL-NF the best column here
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
    assert line.split(" | ")[4].startswith(f"GCSL {current['final']['distance']:.3f}")  # the best column's cell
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
    """A LiDAR run of the side unit (position_unit=200) adopted by the registered reading (half-sides, 100)."""
    side = RunSpec("gcsl", "lidar", 0, 300, variant="side", env_overrides=(("position_unit", 200.0),))
    recorded = configuration(side)
    source = side.result_file(tmp_path / "sweep")
    source.parent.mkdir(parents=True)
    final, curve = {"position_distance": 0.4, "orientation_distance": 1.5}, [{"steps": 150, "position_distance": 0.5}]
    source.write_text(json.dumps({"format": 2, "configuration": recorded, "configuration_hash": "x", "final": final,
                                  "curve": curve}))  # fmt: skip
    registered = RunSpec("gcsl", "lidar", 0, 300)
    adopted = json.loads(adopt(source, registered, tmp_path / "grid", why="half-sides became the unit").read_text())
    assert adopted["final"] == {"position_distance": 0.8, "orientation_distance": 1.5}
    assert adopted["curve"] == [{"steps": 150, "position_distance": 1.0}]
    assert adopted["relabelled"]["rescaled"] == {"position_distance": 2.0}
    assert adopted["configuration"]["env"]["position_unit"] == 100.0 and adopted["configuration"]["env_overrides"] == []
    assert adopted["configuration_hash"] == configuration_hash(configuration(registered))
    del recorded["env"]["position_unit"]  # a run from before the option: it reported in half-sides already
    source.write_text(json.dumps({"format": 2, "configuration": recorded, "configuration_hash": "x", "final": final,
                                  "curve": curve}))  # fmt: skip
    unrecorded = json.loads(adopt(source, registered, tmp_path / "grid2", why="half-sides became the unit").read_text())
    assert unrecorded["final"]["position_distance"] == 0.4 and "rescaled" not in unrecorded["relabelled"]
    with pytest.raises(ValueError, match=r"not a run of lidar__gcsl__seed0: env\.start center"):  # not only a unit
        adopt(source, replace(registered, env_overrides=(("start", "uniform"),)), tmp_path / "grid", why="no")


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


def _pusher_result(folder: Path, variant: str, env_overrides: dict, drop: str | None = None) -> Path:
    """A finished GCSL pusher run of an env reading, as the sweep writes it; ``drop``: an env argument it did not
    record (one added to the env after the run)."""
    spec = RunSpec("gcsl", "pusher", 0, 300, variant=variant, env_overrides=tuple(env_overrides.items()))
    recorded = configuration(spec)
    recorded["env"] = {key: value for key, value in recorded["env"].items() if key != drop}
    path = spec.result_file(folder)
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps({"format": 2, "configuration": recorded, "configuration_hash": "x",
                                "final": {"puck_distance": 0.4, "ee_distance": 0.3}, "curve": []}))  # fmt: skip
    return path


def test_a_changed_env_default_moves_the_runs_of_a_reading_to_its_new_name(tmp_path):
    source = _pusher_result(tmp_path, "", {}, drop="goal_region")  # the registered env, before goal_region existed
    with pytest.raises(ValueError, match=r"not a run of the reading 'ee_body': ee_size 0\.0 -> 0\.05"):  # recorded
        move_to_reading(source, "ee_body", {"ee_size": 0.05}, why="no")
    path = move_to_reading(source, "goal_inside", {"goal_region": None}, why="the goal map became the default")
    assert not source.exists() and path.name == "pusher__gcsl-goal_inside__seed0.json"
    moved = json.loads(path.read_text())
    assert moved["configuration"]["env"]["goal_region"] is None  # the unrecorded argument, as the reading names it
    assert moved["configuration"]["env_overrides"] == [["goal_region", None]]
    assert moved["final"] == {"puck_distance": 0.4, "ee_distance": 0.3}
    assert moved["configuration_hash"] == configuration_hash(moved["configuration"])
    assert moved["relabelled"]["why"] == "the goal map became the default"
    other = _pusher_result(tmp_path / "other", "goal_map", {"goal_region": "map"})
    (tmp_path / "other" / "pusher" / "pusher__gcsl-goal_inside__seed0.json").write_text("{}")
    with pytest.raises(ValueError, match="holds another run"):
        move_to_reading(other, "goal_inside", {"goal_region": "map"}, why="no")
