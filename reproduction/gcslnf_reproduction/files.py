"""The grid's files on disk: one writer per run (a lock file), damaged files moved aside, results read back and
checked field by field (a result that the grid, the report or a migration cannot use is damaged, named)."""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import socket
import time
import warnings
from pathlib import Path
from typing import Any

from gcslnf_reproduction.paths import check_name
from gcslnf_reproduction.tables import ROWS
from sb3_gcslnf.common.checkpoints import write_atomically

__all__ = ["DamagedResult", "RunLock", "RunLocked", "load_result", "move_aside", "remove_stale_locks", "write_atomically"]
RESULT_KEYS = ("configuration", "final", "curve")
KNOWN_FORMATS = (1, 2)  # 1: no configuration hash (``python -m gcslnf_reproduction migrate`` brings it to 2)
COUNTS = ("steps", "eval_freq", "eval_episodes", "final_episodes")


class DamagedResult(ValueError):
    """A result file that does not parse, or lacks what every result holds, or holds it malformed."""


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _configuration_problem(configuration: Any) -> str | None:
    """What makes a recorded configuration unusable (its spec fields' types, its names), or None."""
    if not isinstance(configuration, dict):
        return f"its configuration is {type(configuration).__name__}, not an object"
    missing = [key for key in ("algo", "row", "seed") if key not in configuration]
    if missing:
        return f"it has no {', '.join(missing)} in its configuration"
    try:
        check_name("algo", configuration["algo"])
        check_name("row", configuration["row"])
        check_name("variant", configuration.get("variant", ""), empty=True)
    except ValueError as error:
        return f"its configuration's {error}"
    if configuration["row"] not in ROWS:
        return f"its row {configuration['row']!r} is not a row of the tables ({', '.join(ROWS)})"
    bad = [f"{key} {configuration[key]!r}" for key in ("seed", *COUNTS)
           if key in configuration and not _is_int(configuration[key])]  # fmt: skip
    if bad:
        return f"its configuration's {', '.join(bad)} {'is not an integer' if len(bad) == 1 else 'are not integers'}"
    for key in ("overrides", "env_overrides"):
        pairs = configuration.get(key, [])
        if not isinstance(pairs, list) or not all(isinstance(pair, list) and len(pair) == 2 and isinstance(pair[0], str)
                                                  for pair in pairs):  # fmt: skip
            return f"its configuration's {key} {pairs!r} are not [name, value] pairs"
    if not isinstance(configuration.get("hyperparameters", {}), dict):
        return "its configuration's hyperparameters are not an object"
    return None


def _result_problem(result: dict[str, Any]) -> str | None:
    """What makes a parsed result unusable by ``run``, the report or ``migrate``, or None."""
    found = result.get("format", 1)
    if not _is_int(found) or found not in KNOWN_FORMATS:
        return f"its format {found!r} is not a known result format (the integers {' or '.join(map(str, KNOWN_FORMATS))})"
    problem = _configuration_problem(result["configuration"])
    if problem:
        return problem
    if "configuration_hash" in result:
        try:
            check_name("configuration_hash", result["configuration_hash"])
        except ValueError as error:
            return str(error)
    final = result["final"]
    if not isinstance(final, dict) or not final:
        return "it has no final evaluation"
    if not all(_is_number(value) for value in final.values()):
        return f"its final evaluation holds values that are not numbers ({final!r})"
    missing = [metric for metric in ROWS[result["configuration"]["row"]].metrics if metric not in final]
    if missing:
        return f"its final evaluation lacks its row's {', '.join(missing)}"
    curve = result["curve"]
    if not isinstance(curve, list) or not all(isinstance(point, dict) and _is_int(point.get("steps")) for point in curve):
        return "its curve is not a list of points with their env steps"
    versions = result.get("versions", {})
    if not isinstance(versions, dict) or not all(isinstance(value, str) for value in versions.values()):
        return f"its versions {versions!r} are not names and version strings"
    resumed = result.get("resumed_at_steps", [])
    if not isinstance(resumed, list) or not all(_is_int(steps) for steps in resumed):
        return f"its resumed_at_steps {resumed!r} are not env steps"
    return None


def load_result(path: Path) -> dict[str, Any]:
    """The result in ``path``; a ``DamagedResult`` naming the file and what is wrong with it: not JSON, not a
    result, a format this code does not know, or a field the grid, the report or a migration reads that is
    malformed (a name that is not one, a seed that is not an integer, a final evaluation without its row's
    metrics, ...)."""
    try:
        result = json.loads(path.read_text())
    except ValueError as error:
        raise DamagedResult(f"{path} is not valid JSON ({error})") from None
    except OSError as error:
        raise DamagedResult(f"{path} cannot be read ({error})") from None
    if not isinstance(result, dict) or not all(key in result for key in RESULT_KEYS):
        lacks = RESULT_KEYS if not isinstance(result, dict) else [k for k in RESULT_KEYS if k not in result]
        raise DamagedResult(f"{path} is not a result file: it lacks {', '.join(lacks)}")
    problem = _result_problem(result)
    if problem:
        raise DamagedResult(f"{path} is damaged: {problem}")
    return result


def move_aside(path: Path, reason: str) -> Path:
    """Rename a damaged file to ``<name>.damaged-<unix time>`` beside it, with a warning naming both; the new path."""
    target = path.with_name(f"{path.name}.damaged-{int(time.time())}")
    os.replace(path, target)
    warnings.warn(f"{path} is damaged ({reason}): moved aside to {target.name}", stacklevel=2)
    return target


class RunLocked(RuntimeError):
    """Another live process holds the run's lock."""


class RunLock:
    """One writer per run: an exclusive ``flock`` on a lock file that names its owner (pid, host, start time).

    The kernel releases the lock when its process dies, however it dies, so a lock left by a killed run is never
    in the way (and ``remove_stale_locks`` removes its file); a live owner's lock raises ``RunLocked`` naming its
    pid and host. The file is removed on release, and a lock taken on a file that was removed meanwhile (or whose
    folder was) is taken again on the new one.
    """

    TRIES = 3  # a file held for a moment by ``remove_stale_locks`` is tried again before it counts as a live owner's

    def __init__(self, path: Path):
        self.path = path
        self._descriptor: int | None = None

    def _is_current(self, descriptor: int) -> bool:
        """Whether ``descriptor`` is still the file at ``self.path`` (not removed or replaced since it was opened)."""
        try:
            return os.stat(self.path).st_ino == os.fstat(descriptor).st_ino
        except FileNotFoundError:
            return False

    def acquire(self) -> RunLock:
        busy = 0
        while True:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            try:
                descriptor = os.open(self.path, os.O_CREAT | os.O_RDWR, 0o644)
            except FileNotFoundError:  # the folder was removed between our mkdir and our open: make it again
                continue
            try:
                fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                busy += 1
                if self._is_current(descriptor) and busy >= self.TRIES:
                    owner = self._read(descriptor)
                    os.close(descriptor)
                    raise RunLocked(
                        f"{self.path.stem} is being run by pid {owner.get('pid', '?')} on host {owner.get('host', '?')} "
                        f"(since {owner.get('started', '?')})"
                    ) from None
                os.close(descriptor)
                time.sleep(0.05)
                continue
            if self._is_current(descriptor):
                break
            os.close(descriptor)  # the owner removed it between our open and our lock: lock the new file
        owner = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.strftime("%Y-%m-%d %H:%M:%S")}
        os.ftruncate(descriptor, 0)
        os.pwrite(descriptor, json.dumps(owner).encode(), 0)
        self._descriptor = descriptor
        return self

    @staticmethod
    def _read(descriptor: int) -> dict[str, Any]:
        try:
            owner = json.loads(os.pread(descriptor, 4096, 0) or b"{}")
        except ValueError:
            return {}
        return owner if isinstance(owner, dict) else {}

    def release(self) -> None:
        if self._descriptor is not None:
            self.path.unlink(missing_ok=True)  # while still holding it, so no one locks the removed file unseen
            os.close(self._descriptor)
            self._descriptor = None

    def __enter__(self) -> RunLock:
        return self.acquire()

    def __exit__(self, *exc_info: object) -> None:
        self.release()


def remove_stale_locks(folder: Path) -> list[str]:
    """Remove the lock files in ``folder`` whose holder is gone (a killed run's: no process holds their ``flock``),
    then ``folder`` itself when it is empty; the names of the runs whose lock was removed."""
    removed = []
    for path in sorted(folder.glob("*.lock")) if folder.is_dir() else []:
        try:
            descriptor = os.open(path, os.O_RDWR)
        except OSError:
            continue  # released meanwhile
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(descriptor)  # a live run's
            continue
        with contextlib.suppress(FileNotFoundError):
            if os.stat(path).st_ino == os.fstat(descriptor).st_ino:
                path.unlink()  # while holding it, as ``RunLock.release`` does
                removed.append(path.stem)
        os.close(descriptor)
    with contextlib.suppress(OSError):  # a live run's lock is there
        folder.rmdir()
    return removed
