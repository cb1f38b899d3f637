"""Sphinx configuration of the sb3-gcslnf documentation (Markdown pages through MyST, the API through autodoc)."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "_ext"))  # our own extensions

project = "sb3-gcslnf"
author = "the sb3-gcslnf authors"
copyright = "2026, the sb3-gcslnf authors"
release = (Path(__file__).parents[1] / "sb3_gcslnf" / "version.txt").read_text().strip()

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.viewcode", "mathml"]
html_math_renderer = "mathml"  # formulas as MathML written at build time (_ext/mathml.py): no script, no network
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3
source_suffix = {".md": "markdown"}
exclude_patterns = ["_build"]
suppress_warnings = ["myst.header"]  # pages moved from the README keep their own heading depths

autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_typehints = "none"  # the :param: fields of the docstrings say what each argument is
autodoc_preserve_defaults = True  # defaults as the source writes them (LearnedDistance, nn.SiLU), not their repr

html_theme = "furo"
html_title = f"sb3-gcslnf {release}"
