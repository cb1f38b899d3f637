"""Stops the Ray processes an embedded grid started once its driver is gone, however it went.

Ray's raylet dies with its driver, but its dashboard and runtime-env agents do not when the driver is killed
(SIGKILL, an out-of-memory kill): they stay alive, orphaned. ``python -m gcslnf_reproduction.ray_watchdog PID``
runs in a session of its own beside the driver, keeps the list of the driver's Ray descendants while it lives, and
when it is gone stops those still running (SIGTERM, then SIGKILL after ``GRACE_SECONDS``). Linux only (/proc).
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

POLL_SECONDS = 1.0
GRACE_SECONDS = 5.0


def _stat(pid: int) -> tuple[int, str] | None:
    """(parent pid, start time) of ``pid`` from /proc, or None when it is gone."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return int(fields[1]), fields[19]


def _is_ray(pid: int) -> bool:
    try:
        return b"ray" in Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return False


def ray_descendants(pid: int) -> dict[int, str]:
    """Every Ray process among the descendants of ``pid`` now (its command line names ray), as pid -> start
    time (the start time tells a reused pid apart)."""
    children: dict[int, list[tuple[int, str]]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and (found := _stat(int(entry.name))) is not None:
            children.setdefault(found[0], []).append((int(entry.name), found[1]))
    found_all, todo = {}, [pid]
    while todo:
        for child, started in children.get(todo.pop(), []):
            found_all[child] = started
            todo.append(child)
    return {pid: started for pid, started in found_all.items() if pid != os.getpid() and _is_ray(pid)}


def _alive(processes: dict[int, str]) -> list[int]:
    return [pid for pid, started in processes.items() if (found := _stat(pid)) is not None and found[1] == started]


def watch(driver: int) -> None:
    """Wait for ``driver`` to end, then stop every descendant it had that is still running."""
    known: dict[int, str] = {}
    while _stat(driver) is not None:
        for pid in list(known):  # forget what ended on its own, so a reused pid is never signalled
            if pid not in _alive({pid: known[pid]}):
                del known[pid]
        known.update(ray_descendants(driver))
        time.sleep(POLL_SECONDS)
    for signal_number in (signal.SIGTERM, signal.SIGKILL):
        for pid in _alive(known):
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal_number)
        deadline = time.monotonic() + GRACE_SECONDS
        while _alive(known) and time.monotonic() < deadline:
            time.sleep(0.1)


def start_watchdog() -> subprocess.Popen | None:
    """Start the watchdog of this process in a session of its own; None where there is no /proc."""
    if not Path("/proc/self/stat").exists():
        return None
    command = [sys.executable, "-m", "gcslnf_reproduction.ray_watchdog", str(os.getpid())]
    return subprocess.Popen(command, start_new_session=True, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL)


if __name__ == "__main__":
    watch(int(sys.argv[1]))
