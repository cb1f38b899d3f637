"""A run of a former default unit is relabelled in place to the current one: its metric rescaled, nothing else."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from gcslnf_reproduction.identity import configuration_hash, current_configuration
from gcslnf_reproduction.relabel import relabel_folder, relabel_units

GRID = Path(__file__).parents[1] / "grid" / "results"


def as_former_default(path: Path) -> dict:
    """The committed LiDAR run at ``path`` as it was written when the side (200) was the unit: the position halved."""
    result = json.loads(path.read_text())
    configuration = {**result["configuration"], "env": {**result["configuration"]["env"], "position_unit": 200.0}}

    def halved(figures: dict) -> dict:
        return {key: value / 2 if key == "position_distance" else value for key, value in figures.items()}

    return {**{key: value for key, value in result.items() if key != "relabelled"}, "configuration": configuration,
            "configuration_hash": configuration_hash(configuration), "final": halved(result["final"]),
            "curve": [halved(point) for point in result["curve"]]}  # fmt: skip


def test_a_run_of_the_former_unit_becomes_the_current_run_with_its_position_rescaled(tmp_path):
    committed = GRID / "lidar" / "lidar__gcslnf__seed0.json"
    (tmp_path / "lidar").mkdir()
    former = tmp_path / "lidar" / committed.name
    former.write_text(json.dumps(as_former_default(committed)))
    assert relabel_units(former, why="half-sides") is not None
    relabelled, original = json.loads(former.read_text()), json.loads(committed.read_text())
    assert relabelled["final"] == original["final"] and relabelled["curve"] == original["curve"]
    assert relabelled["configuration_hash"] == configuration_hash(current_configuration(relabelled["configuration"]))
    assert relabelled["relabelled"]["rescaled"] == {"position_distance": 2.0}
    assert relabel_units(former, why="again") is None  # current now: nothing to do


def test_a_run_that_differs_by_more_than_a_unit_or_is_a_kept_copy_is_left_alone(tmp_path):
    committed = GRID / "lidar" / "lidar__gcslnf__seed0.json"
    result = as_former_default(committed)
    result["configuration"]["hyperparameters"] = {**result["configuration"]["hyperparameters"], "alpha": 0.3}
    (tmp_path / "lidar").mkdir()
    other = tmp_path / "lidar" / committed.name
    other.write_text(json.dumps(result))
    before = other.read_text()
    assert relabel_units(other, why="no") is None and other.read_text() == before
    shutil.copy(other, tmp_path / "lidar" / "lidar__gcslnf__seed0.0123456789abcdef.json")
    assert list(relabel_folder(tmp_path, why="no")) == []
