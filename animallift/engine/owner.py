"""Who made a temporary directory, so leftovers of killed runs can be removed without touching live work.

Every temporary directory the engine creates (store ``.tmp-*``, ``.scratch-*``, ``.trash-*``; OUT's hidden
``.<stem>.al-partial-*`` / ``.al-old-*``, half-written files ``.<name>.<token>.tmp``) carries an *owner
token* in its name: ``<host>@<pid>@<start>@<random>`` =
8 hex digits of the host name's sha256, the process id and the process start time (clock ticks since boot,
``/proc/<pid>/stat`` field 22; 0 where unknown). A name, not a file inside, so there is no moment when the
directory exists without its owner. A leftover is *dead* when its token names this host and that process is
gone (or the pid now belongs to a process that started at another time); directories of other hosts, and
names from older versions without a token, count as dead only when older than :data:`STALE_AFTER_S`.
Permissions: directories made here get the process's normal mode (``0o777 & ~umask``), never mkdtemp's 0700.
"""
from __future__ import annotations

import functools
import hashlib
import os
import re
import socket
import time
import uuid
from pathlib import Path

STALE_AFTER_S = 3600.0
"""A temporary directory without a usable owner token is a leftover only after this long (it may be live)."""

_TOKEN = re.compile(r"(?P<host>[0-9a-f]{8})@(?P<pid>\d+)@(?P<start>\d+)@[0-9a-f]{8}")


@functools.lru_cache(maxsize=1)
def host_id() -> str:
    return hashlib.sha256(socket.gethostname().encode()).hexdigest()[:8]


def _start_time(pid: int) -> int:
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            stat = fh.read().decode(errors="replace")
        return int(stat.rsplit(")", 1)[1].split()[19])  # field 22, counted after the "(comm)" field
    except (OSError, ValueError, IndexError):
        return 0


def token() -> str:
    """``host@pid@start@random``: a fresh, unique owner token of this process."""
    pid = os.getpid()
    return f"{host_id()}@{pid}@{_start_time(pid)}@{uuid.uuid4().hex[:8]}"


def owner_alive(name: str) -> bool | None:
    """True/False when ``name`` ends with a token of this host and its process is alive/dead; None when the
    name has no token or names another host (the caller falls back to age)."""
    m = _TOKEN.search(name)
    if m is None or m["host"] != host_id():
        return None
    pid, start = int(m["pid"]), int(m["start"])
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # alive, another user's process
    now = _start_time(pid)
    return not (start and now and now != start)  # a recycled pid started at another time


def is_dead_leftover(path: Path, now: float | None = None) -> bool:
    """Whether the temporary directory ``path`` belongs to no live run (see the module docstring)."""
    alive = owner_alive(path.name)
    if alive is not None:
        return not alive
    try:
        age = (now if now is not None else time.time()) - path.lstat().st_mtime
    except OSError:
        return False
    return age > STALE_AFTER_S


@functools.lru_cache(maxsize=1)
def umask() -> int:
    """The process umask, read without changing it where Linux allows (threads may be creating files)."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    old = os.umask(0o022)
    os.umask(old)
    return old


def make_dir(parent: Path, prefix: str) -> Path:
    """A new empty directory ``parent/<prefix><token>`` with normal permissions (parent created if needed)."""
    parent.mkdir(parents=True, exist_ok=True)
    path = parent / f"{prefix}{token()}"
    os.mkdir(path)  # mode 0o777 filtered by the umask, as any directory the user makes
    return path


def normal_file_mode() -> int:
    return 0o666 & ~umask()
