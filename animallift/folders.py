"""Who owns an ``--out`` folder that a command fills with files of fixed names: the training runs
(``pipeline train``, ``train-heads``, ``train-prior``, ``train-texture``), ``pipeline template`` and
``pipeline eval``.

A trainer replaces ``RUN/final/`` (and ``best/``), prunes ``RUN/checkpoints/step_*`` and rewrites its logs, and
template/eval rewrite their reports, so pointed at a folder of the user's (``--out ~/project`` holding a
``final/`` of their own) they would delete files no run wrote. Each such command therefore claims its folder
first: a new or empty folder gets the marker file ``.animallift-folder`` naming the command; a folder holding
that marker of the same command is reused (resume, cached features, a rerun); anything else is refused with one
line before a byte is written. Folders from before the marker are recognised by a file only that command writes
(its ``legacy`` paths) and get the marker then. (``pipeline run -o`` has its own per-photo marker,
engine/runner.py; derived asset dirs their provenance.json, usd/asset_dir.py.)
"""
from __future__ import annotations

import json
import os
import time
from pathlib import Path

from animallift.errors import InputError

FOLDER_MARKER = ".animallift-folder"
FOLDER_FORMAT = "animallift-folder"


def _read_marker(path: Path) -> str | None:
    """The command named by the marker at ``path``, or None when it is not one of ours."""
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if isinstance(data, dict) and data.get("format") == FOLDER_FORMAT and isinstance(data.get("command"), str):
        return data["command"]
    return None


def _write_marker(path: Path, command: str) -> bool:
    """Create the marker exclusively; False when it already exists (another process of the same run won)."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    except FileExistsError:
        return False
    with os.fdopen(fd, "w") as f:
        f.write(json.dumps({"format": FOLDER_FORMAT, "command": command}, sort_keys=True) + "\n")
    return True


def listing(folder: Path, most: int = 3) -> str:
    """The first ``most`` names in ``folder`` (sorted) and how many more: for one-line refusals."""
    names = sorted(p.name for p in folder.iterdir())
    return ", ".join(names[:most]) + (f" and {len(names) - most} more" if len(names) > most else "")


def claim_folder(folder: str | os.PathLike, command: str, legacy: tuple[str, ...] = (), what: str = "a run") -> Path:
    """Make ``folder`` this command's output folder, or raise InputError (nothing written, nothing deleted).

    ``command``: e.g. "pipeline train". ``legacy``: paths inside ``folder`` that only this command writes, which
    mark an output folder of it from before the marker. Safe to call from every process of a distributed run.
    """
    run = Path(folder)
    if run.is_symlink() or (run.exists() and not run.is_dir()):
        raise InputError(f"--out {run} is not a folder; pass --out with a new folder")
    try:
        run.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the folder {run} ({exc.strerror or exc}); pass --out with a "
                         f"writable folder") from None
    marker = run / FOLDER_MARKER
    if marker.is_file():
        owner = _read_marker(marker)
        if owner == command:
            return run
        whose = f"the output folder of `{owner}`" if owner else f"a folder with an unreadable {FOLDER_MARKER}"
        raise InputError(f"--out {run} is {whose}, not of `{command}`; pass --out with a new folder")
    if any(run.iterdir()) and not any((run / rel).exists() for rel in legacy):
        raise InputError(f"--out {run} already holds files that `{command}` did not write ({listing(run)}); {what} "
                         f"would replace files there, so pass --out with a new or empty folder")
    if not _write_marker(marker, command):  # another process of this run (or another command) was first
        for _ in range(50):  # it may still be writing the marker's one line
            if _read_marker(marker) is not None:
                break
            time.sleep(0.02)
        if _read_marker(marker) != command:
            raise InputError(f"--out {run} was just claimed by another command; pass --out with a new folder")
    return run
