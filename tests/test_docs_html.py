"""The built docs site, read as a reader gets it: each documented class shows every public method and property this
package gives it, every name ``sb3_gcslnf`` exports has an entry, and the formulas are MathML written at build time
(no LaTeX left raw, no script fetched from a network)."""

from __future__ import annotations

import importlib
import inspect
import os
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import pytest

import sb3_gcslnf

for module in ("sphinx", "myst_parser", "furo", "latex2mathml"):
    pytest.importorskip(module, reason=f"{module} is not installed: the docs extra builds the site (pip install -e '.[docs]')")

ROOT = Path(__file__).parents[1]
SKIPPED_TAGS = {"pre", "code", "script", "style", "math", "textarea"}  # code, and the MathML itself
RAW_MATH = re.compile(r"\\\(|\\\[|\$[^$\n]+\$")  # \( ... \), \[ ... \], $...$ and $$...$$


class Page(HTMLParser):
    """One HTML page: its API entries (the id of each signature of a ``dl.py`` entry, by kind: class, method,
    property, function, data, ...), its text outside code and formulas, its MathML and its scripts' sources."""

    def __init__(self, html: str) -> None:
        super().__init__()
        self.entries: dict[str, str] = {}
        self.text: list[str] = []
        self.math: list[str] = []
        self.scripts: list[str] = []
        self._kind: str | None = None  # the kind of the dl.py entry whose signature comes next
        self._skipped: list[str] = []  # the open tags whose text is not prose
        self.feed(html)

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        attributes = dict(attrs)
        classes = (attributes.get("class") or "").split()
        if tag == "dl" and "py" in classes:
            self._kind = next(name for name in classes if name != "py")
        elif tag == "dt" and self._kind is not None and attributes.get("id"):
            self.entries[str(attributes["id"])] = self._kind
            self._kind = None
        elif tag == "script" and attributes.get("src"):
            self.scripts.append(str(attributes["src"]))
        if tag == "math":
            self.math.append("")
        if tag in SKIPPED_TAGS:
            self._skipped.append(tag)

    def handle_endtag(self, tag: str) -> None:
        if self._skipped and self._skipped[-1] == tag:
            self._skipped.pop()

    def handle_data(self, data: str) -> None:
        if not self._skipped:
            self.text.append(data)
        elif "math" in self._skipped:
            self.math[-1] += data


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> dict[str, Page]:
    """The docs built once from this checkout with the CI's command (warnings are errors), page name -> page."""
    out = tmp_path_factory.mktemp("docs") / "html"
    paths = [str(ROOT), *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
    environment = {**os.environ, "PYTHONPATH": os.pathsep.join(paths)}
    command = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", str(ROOT / "docs"), str(out)]
    built = subprocess.run(command, env=environment, capture_output=True, text=True, timeout=600)
    assert built.returncode == 0, built.stdout[-3000:] + built.stderr[-3000:]
    return {str(path.relative_to(out)): Page(path.read_text()) for path in sorted(out.rglob("*.html"))}


def documented_object(name: str) -> Any:
    """The object an entry's id names: the longest importable module prefix, then attributes."""
    parts = name.split(".")
    for split in range(len(parts), 0, -1):
        try:
            found = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for attribute in parts[split:]:
            found = getattr(found, attribute)
        return found
    raise ImportError(name)


def public_api(cls: type) -> set[str]:
    """The public methods (class and static ones too) and properties of ``cls`` that this package defines, in
    ``cls`` itself or in one of its bases; those it inherits from SB3, torch or Python are not counted."""
    names = set()
    for name in dir(cls):
        owner = next((base for base in cls.__mro__ if name in vars(base)), None)
        if name.startswith("_") or owner is None or owner.__module__.split(".")[0] != "sb3_gcslnf":
            continue
        member = vars(owner)[name]
        if inspect.isfunction(member) or isinstance(member, (classmethod, staticmethod, property)):
            names.add(name)
    return names


def test_each_documented_class_shows_the_methods_the_package_gives_it(site):
    classes = {name: page for page, parsed in site.items() for name, kind in parsed.entries.items() if kind == "class"}
    assert len(classes) > 20, sorted(classes)
    missing = {}
    for name, page in classes.items():
        entries = site[page].entries
        absent = sorted(member for member in public_api(documented_object(name)) if f"{name}.{member}" not in entries)
        if absent:
            missing[f"{name} ({page})"] = absent
    assert not missing, f"public methods or properties missing from their class's page: {missing}"


def test_every_name_the_package_exports_has_an_entry(site):
    documented = [documented_object(name) for parsed in site.values() for name, kind in parsed.entries.items()
                  if kind in ("class", "function", "data")]  # fmt: skip
    exported = [name for name in sb3_gcslnf.__all__ if name != "__version__"]
    missing = [name for name in exported if not any(getattr(sb3_gcslnf, name) is entry for entry in documented)]
    assert not missing, f"exported by sb3_gcslnf, on no page of the docs: {missing}"


def test_the_formulas_are_mathml_and_no_latex_is_left_raw(site):
    for page in ("algorithms/gcslnf.html", "algorithms/wgcsl.html", "algorithms/crl.html"):
        assert site[page].math, f"{page} has no MathML formula"
    raw = {page: RAW_MATH.findall("".join(parsed.text)) for page, parsed in site.items()}
    assert not {page: found for page, found in raw.items() if found}, "LaTeX left unconverted in the pages' text"
    unknown = {page: [formula for formula in parsed.math if "\\" in formula] for page, parsed in site.items()}
    assert not {page: found for page, found in unknown.items() if found}, "LaTeX commands left in the MathML"


# a page for the math extension alone: inline math, a numbered equation, two equations in one block, a command
# latex2mathml does not know
MATH_PAGE = r"""Formulas
========

Inline :math:`\log p`.

.. math::
   :label: first

   a^2 + b^2 = c^2

.. math::

   x = 1

   y = 2

.. math:: \foo x
"""


def test_the_math_extension_numbers_and_splits_display_math_and_warns_on_unknown_commands(tmp_path):
    source = tmp_path / "source"
    source.mkdir()
    extension = str(ROOT / "docs" / "_ext")
    (source / "conf.py").write_text(f"import sys\nsys.path.insert(0, {extension!r})\nextensions = ['mathml']\n")
    (source / "index.rst").write_text(MATH_PAGE)
    command = [sys.executable, "-m", "sphinx", "-q", "-b", "html", str(source), str(tmp_path / "html")]
    built = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stderr
    assert "latex2mathml does not know \\foo" in built.stderr
    html = (tmp_path / "html" / "index.html").read_text()
    assert html.count('display="inline"') == 1 and html.count('display="block"') == 4
    assert html.count('class="eqno"') == 1 and '<span class="eqno">(1)' in html
    assert '<mi>log</mi><mspace width="0.1667em"></mspace><mi>p</mi>' in html  # TeX's thin space after log
    assert "mathjax" not in html.lower()  # the extension alone is picked as the renderer
    assert 'href="_static/mathml.css' in html and (tmp_path / "html" / "_static" / "mathml.css").exists()


def test_the_pages_fetch_no_script_from_a_network(site):
    remote = {page: [src for src in parsed.scripts if "//" in src] for page, parsed in site.items()}
    assert not {page: found for page, found in remote.items() if found}
