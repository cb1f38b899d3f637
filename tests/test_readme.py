"""The README's set-up commands: exactly two, and CI runs the test one verbatim."""

import re
from pathlib import Path

ROOT = Path(__file__).parents[1]


def test_ci_runs_the_readme_test_command_and_the_readme_has_two_set_up_commands():
    setup = (ROOT / "README.md").read_text().split("## Set-up", 1)[1].split("\n## ", 1)[0]
    commands = re.findall(r"```bash\n(.*?)\n```", setup, flags=re.S)
    assert len(commands) == 2
    main_job, tests = commands
    assert "examples/train_point_mass.py" in main_job and (ROOT / "examples/train_point_mass.py").exists()
    assert "pytest" in tests
    ci_lines = (ROOT / ".ci/run").read_text().splitlines()
    assert tests in ci_lines
    assert "set -euo pipefail" in ci_lines  # a failing (or empty, exit 5) pytest run fails CI
