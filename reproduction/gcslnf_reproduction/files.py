"""The grid's files on disk: one writer per run (a lock file), damaged files moved aside, results read back."""

from __future__ import annotations

import fcntl
import json
import os
import socket
import time
import warnings
from pathlib import Path
from typing import Any

from sb3_gcslnf.common.checkpoints import write_atomically

__all__ = ["DamagedResult", "RunLock", "RunLocked", "load_result", "move_aside", "write_atomically"]
RESULT_KEYS = ("configuration", "final", "curve")


class DamagedResult(ValueError):
    """A result file that does not parse, or lacks what every result holds."""


def load_result(path: Path) -> dict[str, Any]:
    """The result in ``path``; a ``DamagedResult`` naming the file and what is wrong with it."""
    try:
        result = json.loads(path.read_text())
    except ValueError as error:
        raise DamagedResult(f"{path} is not valid JSON ({error})") from None
    if not isinstance(result, dict) or not all(key in result for key in RESULT_KEYS):
        raise DamagedResult(f"{path} is not a result file: it lacks {', '.join(k for k in RESULT_KEYS if k not in result)}")
    if not result["final"] or not isinstance(result["final"], dict):
        raise DamagedResult(f"{path} has no final evaluation")
    missing = [key for key in ("algo", "row", "seed") if key not in result["configuration"]]
    if missing:
        raise DamagedResult(f"{path} has no {', '.join(missing)} in its configuration")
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
    in the way; a live owner's lock raises ``RunLocked`` naming its pid and host. The file is removed on release,
    and a lock taken on a file that was removed meanwhile is taken again on the new one.
    """

    def __init__(self, path: Path):
        self.path = path
        self._descriptor: int | None = None

    def acquire(self) -> RunLock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        while True:
            descriptor = os.open(self.path, os.O_CREAT | os.O_RDWR, 0o644)
            try:
                fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                owner = self._read(descriptor)
                os.close(descriptor)
                raise RunLocked(
                    f"{self.path.stem} is being run by pid {owner.get('pid', '?')} on host {owner.get('host', '?')} "
                    f"(since {owner.get('started', '?')})"
                ) from None
            try:
                same_file = os.stat(self.path).st_ino == os.fstat(descriptor).st_ino
            except FileNotFoundError:
                same_file = False
            if same_file:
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
