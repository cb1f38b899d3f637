"""The grid's paths and the names they are made of.

Every file or folder the grid, a sweep or a migration writes, renames or removes lies inside its results folder
(``inside``, the one check, made where a path is built and again where a folder is removed), and every name taken
from a spec or a stored result (an algorithm, a row, a variant, a configuration hash) is a single path component:
letters, digits, "_" and "-" (``check_name``), so that no name reaches another folder.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from typing import Any

NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]{0,99}")
NAME_RULE = "1 to 100 letters, digits, '_' or '-', starting with a letter or a digit"


class OutsideResults(ValueError):
    """A path the grid would write or remove that resolves outside its results folder."""


def check_name(kind: str, value: Any, empty: bool = False) -> str:
    """``value`` when it is a name (or "" where ``empty``); else a ValueError naming ``kind`` and the value."""
    if isinstance(value, str) and (NAME.fullmatch(value) or (empty and value == "")):
        return value
    raise ValueError(f"{kind} {value!r} is not a name: it must be {NAME_RULE}" + (" (or empty)" if empty else ""))


def inside(results: Path, path: Path) -> Path:
    """``path`` when it resolves (symbolic links followed) to a place strictly inside ``results``; else an
    ``OutsideResults`` naming both."""
    base, target = Path(results).resolve(), Path(path).resolve()
    if target == base or base not in target.parents:
        raise OutsideResults(
            f"{path} resolves to {target}, outside the results folder {base}: the grid writes and removes only inside it"
        )
    return path


def remove_tree(results: Path, folder: Path) -> None:
    """Remove ``folder`` and what it holds, once ``inside`` has checked that it lies inside ``results``."""
    shutil.rmtree(inside(results, folder), ignore_errors=True)
