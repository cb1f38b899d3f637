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


def test_the_readme_is_a_front_page_and_its_summary_is_the_reports():
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 250
    shown = readme.split("<!-- summary: reproduction/grid/summary.md -->\n", 1)[1].split("\n<!-- end of summary -->", 1)[0]
    assert shown == (ROOT / "reproduction" / "grid" / "summary.md").read_text().strip()  # written by the report, copied here
    assert "2509.03206" in readme and "Autonomous Learning From Success and Failure" in readme
    for link in re.findall(r"\]\(((?:docs|CHANGELOG|CONTRIBUTING|CITATION|LICENSE)[^)#]*)\)", readme):
        assert (ROOT / link).exists(), link
