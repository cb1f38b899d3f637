"""Math written into the HTML as MathML at build time (LaTeX converted by latex2mathml), which browsers draw
themselves: the pages need no script and no network to show their formulas.

Inline math (``$...$``, ``:math:``) becomes an inline ``<math>`` element; display math (``$$...$$``, the ``math``
directive) one block ``<math>`` per equation (equations are separated by blank lines), in a ``div.math`` with its
number where it has one. LaTeX that latex2mathml cannot convert, or a command it does not know, is a warning
naming the page and line (an error under ``sphinx-build -W``). ``mathml_static/mathml.css`` asks for a math font.
"""

from __future__ import annotations

import html
import re
from pathlib import Path
from typing import Any

from docutils import nodes
from latex2mathml.converter import convert
from sphinx.application import Sphinx
from sphinx.locale import _
from sphinx.util import logging
from sphinx.util.math import get_node_equation_number
from sphinx.writers.html5 import HTML5Translator

logger = logging.getLogger(__name__)

# latex2mathml keeps a command it does not know as the text of a token element, e.g. <mi>\foo</mi>
UNKNOWN_COMMAND = re.compile(r"\\[A-Za-z]+")
# an operator name (\log, \max, ...: latex2mathml's only <mi> of several letters) not followed by an opening fence
OPERATOR_NAME = re.compile(r"(<mi>[A-Za-z]{2,}</mi>)(?!<mo[^>]*>(?:&#x00028;|\[|&#x0007B;))")
THIN_SPACE = '<mspace width="0.1667em"></mspace>'
STATIC = Path(__file__).parent / "mathml_static"


def to_mathml(latex: str, display: str, node: nodes.Element) -> str:
    """``latex`` as a MathML ``<math>`` element (``display`` is ``"inline"`` or ``"block"``); where it cannot be
    converted, a warning and the LaTeX itself as code."""
    try:
        converted = convert(latex.strip(), display=display)
    except Exception as error:  # latex2mathml raises its own exceptions, and IndexError or the like on odd input
        logger.warning("cannot convert the LaTeX %r to MathML: %s", latex, error or type(error).__name__, location=node)
        return f'<code class="math-error">{html.escape(latex)}</code>'
    unknown = sorted(set(UNKNOWN_COMMAND.findall(converted)))
    if unknown:
        logger.warning("latex2mathml does not know %s in %r", ", ".join(unknown), latex, location=node)
    return OPERATOR_NAME.sub(rf"\1{THIN_SPACE}", converted)  # TeX's thin space: log p, but log(x)


def equations(node: nodes.math_block) -> list[str]:
    """The equations of a display math node: its paragraphs, or the whole text with ``:nowrap:``."""
    text = node.astext()
    if node.get("nowrap"):
        return [text]
    return [part for part in re.split(r"\n\s*\n", text) if part.strip()]


def visit_math(translator: HTML5Translator, node: nodes.math) -> None:
    translator.body.append(to_mathml(node.astext(), "inline", node))
    raise nodes.SkipNode


def visit_math_block(translator: HTML5Translator, node: nodes.math_block) -> None:
    translator.body.append(translator.starttag(node, "div", CLASS="math"))
    if node.get("number"):
        translator.body.append(f'<span class="eqno">({get_node_equation_number(translator, node)})')
        translator.add_permalink_ref(node, _("Link to this equation"))
        translator.body.append("</span>")
    translator.body.extend(to_mathml(equation, "block", node) for equation in equations(node))
    translator.body.append("</div>\n")
    raise nodes.SkipNode


def add_static_folder(app: Sphinx) -> None:
    # a new list: the default one may be shared by every Sphinx application of the process
    app.config.html_static_path = [*app.config.html_static_path, str(STATIC)]


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_html_math_renderer("mathml", (visit_math, None), (visit_math_block, None))
    app.connect("builder-inited", add_static_folder)
    app.add_css_file("mathml.css")
    return {"parallel_read_safe": True, "parallel_write_safe": True}
