"""The content-addressed artifact store: ``<root>/<stage>/<key>/`` = ``manifest.json`` + payload files.

Writes are atomic: a stage's files go into a temporary directory beside the entry, the manifest (with the
sha256 and size of every payload file) is written last, and one ``rename`` publishes the entry. Concurrent
runs on one cache are safe: the first rename wins, a loser discards its copy and uses the winner's entry.
An entry without a readable manifest, or whose payload is missing, has the wrong size (checked on every
lookup) or the wrong digest (checked whenever the payload is loaded) is corrupt and gets recomputed.

Ownership: a store carries the marker file ``<root>/.animallift-store`` (written when the store is created);
nothing ever deletes in, or writes into, a folder that has neither the marker nor the strict layout of a store
made before the marker existed (:meth:`Store.kind`; such a store is adopted — the marker written — on its next
write). Reading needs no write access: a fully cached store on a read-only mount serves a run.
Temporary directories carry an owner token (:mod:`.owner`); :meth:`Store.reap` removes those of dead runs.
"""
from __future__ import annotations

import datetime as _dt
import errno
import json
import os
import platform
import re
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

from animallift.engine import owner
from animallift.engine.codecs import CODECS
from animallift.engine.errors import CorruptEntryError, PipelineError
from animallift.engine.keys import DigestCache, raw_file_digest

MANIFEST_SCHEMA = 1
ENV_VAR = "PIPELINE_ARTIFACTS"
RUNS_DIR = "_runs"
DIGESTS_DIR = "_digests"
MARKER = ".animallift-store"
MARKER_FORMAT = "animallift-artifacts"
MARKER_VERSION = 1
LEFTOVER_PREFIXES = (".tmp-", ".scratch-", ".trash-")
_LIBS = ("numpy", "dask", "distributed", "torch", "safetensors", "OpenImageIO", "pxr")
_KEY = re.compile(r"^[0-9a-f]{64}$")
_STAGE = re.compile(r"^[a-z][a-z0-9_]*$")
_FULL = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG}
_DENIED = {errno.EACCES, errno.EPERM, errno.EROFS}


class StoreError(PipelineError):
    """The artifacts folder cannot be used: not a store, not writable, full."""


def _errno_of(exc: OSError) -> tuple[int | None, str]:
    """(errno, reason) of an OSError; ``shutil.Error`` (copytree) carries its per-file errors only as text in a
    list, so the first ``[Errno N] ...`` there is the one that counts."""
    if exc.errno is not None:
        return exc.errno, exc.strerror or os.strerror(exc.errno)
    items = exc.args[0] if exc.args and isinstance(exc.args[0], list) else []
    for item in items:
        m = re.search(r"\[Errno (\d+)\] ([^:'\]]+)", str(item[-1] if isinstance(item, tuple) else item))
        if m:
            return int(m.group(1)), m.group(2).strip()
    text = str(exc).splitlines()[0][:80] if str(exc) else ""
    return None, text or type(exc).__name__


def io_problem(exc: OSError, what: str, fix: str) -> str:
    """One line for an OSError while writing ``what``: full / read-only / other, and the fix."""
    code, reason = _errno_of(exc)
    if code in _FULL:
        why = f"is full ({os.strerror(code)})"
    elif code in _DENIED:
        why = f"is not writable ({os.strerror(code)})"
    else:
        why = f"cannot be written ({reason})"
    return f"{what} {why}; {fix}"


@dataclass(frozen=True)
class Entry:
    """A valid cache entry: its directory and parsed manifest."""

    stage: str
    key: str
    path: Path
    manifest: dict


def resolve_root(artifacts: str | os.PathLike | None = None) -> Path:
    """Cache root: ``--artifacts DIR``, else ``$PIPELINE_ARTIFACTS``, else ``./artifacts``."""
    return Path(artifacts or os.environ.get(ENV_VAR) or "artifacts").absolute()


def library_versions() -> dict[str, str]:
    """Versions of the key libraries already imported in this process (never imports anything)."""
    out = {"python": platform.python_version()}
    for name in _LIBS:
        mod = sys.modules.get(name)
        if mod is not None:
            out[name] = str(getattr(mod, "__version__", None) or getattr(mod, "VERSION", "?"))
    return out


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same directory and ``os.replace``; the file
    gets normal permissions (0666 & ~umask; mkstemp would leave 0600). The temp is named by this process's owner
    token (``.<name>.<token>.tmp``) so a killed run's leftover is told from a live one's: animallift.atomic's
    writer names its temps otherwise."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.parent / f".{path.name}.{owner.token()}.tmp"
    try:
        with open(tmp, "x") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _read_only(path: Path) -> bool:
    try:
        return bool(os.statvfs(path).f_flag & os.ST_RDONLY)
    except OSError:
        return False


def _normal_modes(root: Path) -> None:
    """Give every file and folder below ``root`` the process's normal mode (0666/0777 & ~umask), so a cache
    shared by a team is readable by it."""
    fmode, dmode = owner.normal_file_mode(), 0o777 & ~owner.umask()
    for p in root.rglob("*"):
        if not p.is_symlink():
            os.chmod(p, dmode if p.is_dir() else fmode)


def _unlisted(entry: Path, payload: dict) -> str:
    """What in ``entry`` its manifest does not account for ("" when nothing): a symlink (served, its target
    would be copied into OUT: a shared cache would leak the files it points at), a payload path that leaves
    the entry, or a file the manifest does not list."""
    for rel in payload:
        parts = Path(rel).parts
        if not isinstance(rel, str) or not parts or Path(rel).is_absolute() or ".." in parts:
            return f"payload path {rel!r} leaves the entry"
    listed = set(payload) | {"manifest.json"}
    for dirpath, dirnames, filenames in os.walk(entry):  # never follows links
        here = Path(dirpath)
        for name in dirnames + filenames:
            p = here / name
            rel = p.relative_to(entry).as_posix()
            if p.is_symlink():
                return f"{rel} is a symlink"
            if name in filenames and rel not in listed:
                return f"{rel} is not in its manifest"
    return ""


def inside(path: Path, folder: Path) -> bool:
    """Whether ``path``, every link resolved, is ``folder`` or below it (``folder`` resolved too)."""
    try:
        real, base = path.resolve(), folder.resolve()
    except (OSError, RuntimeError):  # a link loop
        return False
    return real == base or base in real.parents


def _valid_manifest(entry: Path, stage: str) -> bool:
    try:
        m = json.loads((entry / "manifest.json").read_text())
    except (OSError, ValueError):
        return False
    return isinstance(m, dict) and m.get("stage") == stage and m.get("key") == entry.name


class Store:
    """Artifact store rooted at ``root`` (created, with its marker, on first write)."""

    def __init__(self, root: str | os.PathLike):
        self.root = Path(root).absolute()
        self._writable = False
        self._offender: Path | None = None

    def entry_dir(self, stage: str, key: str) -> Path:
        return self.root / stage / key

    # -- ownership ----------------------------------------------------------------------------------------
    def kind(self) -> str:
        """``store`` (marker present), ``legacy`` (no marker, but the strict layout of an older store: every
        top-level folder a stage of valid entries, or ``_runs``), ``empty`` (missing or empty folder) or
        ``foreign`` (anything else: never written into, never deleted from)."""
        kind, self._offender = self._kind()
        return kind

    def _kind(self) -> tuple[str, Path | None]:
        marker = self.root / MARKER
        if marker.is_file():
            try:
                data = json.loads(marker.read_text())
                ok = isinstance(data, dict) and data.get("format") == MARKER_FORMAT
                return ("store", None) if ok else ("foreign", marker)
            except (OSError, ValueError):
                return "foreign", marker
        if not self.root.exists():
            return "empty", None
        if not self.root.is_dir():
            return "foreign", self.root
        # a marker being written by a concurrent first run (``.<MARKER>.<owner>.tmp``) is ours, not foreign
        children = sorted(c for c in self.root.iterdir()
                          if not (c.name.startswith(f".{MARKER}.") and c.name.endswith(".tmp") and c.is_file()))
        if not children:
            return "empty", None
        entries = 0
        for top in children:
            if top.name in (RUNS_DIR, DIGESTS_DIR) and top.is_dir() and not top.is_symlink():
                odd = [f for f in top.iterdir() if not f.is_file()]
                if odd:
                    return "foreign", odd[0]
                continue
            if not (_STAGE.match(top.name) and top.is_dir() and not top.is_symlink()):
                return "foreign", top
            for e in top.iterdir():
                if e.name.startswith(LEFTOVER_PREFIXES) and e.is_dir():
                    continue
                if not (_KEY.match(e.name) and e.is_dir() and _valid_manifest(e, top.name)):
                    return "foreign", e
                entries += 1
        return ("legacy", None) if entries else ("foreign", children[0])

    def not_ours(self) -> str:
        offender = getattr(self, "_offender", None) or self.root
        what = "it is a file" if offender == self.root else f"{offender} is not part of a store's layout"
        return (f"{self.root} is not an AnimalLift artifacts store (no {MARKER} marker, and {what}); pass "
                f"--artifacts with an empty or new folder (a store from an older AnimalLift is recognised "
                f"once everything in it is a valid entry)")

    def require_ours(self) -> str:
        """The :meth:`kind` when the store may be cleaned (store, legacy, empty); StoreError otherwise."""
        kind = self.kind()
        if kind == "foreign":
            raise StoreError(self.not_ours())
        return kind

    def prepare_write(self) -> None:
        """Make sure writes may go here: create the root and its marker, adopt a legacy store; StoreError if
        the folder is not ours or not writable. Cheap after the first call."""
        if self._writable:
            return
        kind = self.kind()
        if kind == "foreign":
            raise StoreError(self.not_ours())
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            if kind != "store":
                atomic_write_text(self.root / MARKER, json.dumps(
                    {"format": MARKER_FORMAT, "version": MARKER_VERSION, "manifest_schema": MANIFEST_SCHEMA},
                    sort_keys=True) + "\n")
            if not os.access(self.root, os.W_OK | os.X_OK):  # EROFS / EACCES, leaving nothing behind
                raise PermissionError(errno.EROFS if _read_only(self.root) else errno.EACCES,
                                      "read-only" if _read_only(self.root) else "permission denied")
        except OSError as exc:
            raise StoreError(io_problem(exc, f"cache {self.root}", "pass --artifacts with a writable folder "
                                        "(a fully cached store can be read-only)")) from None
        self._writable = True

    @property
    def digests(self) -> DigestCache:
        """The persistent file-digest cache of this store (reads always; writes only into a store of ours)."""
        return DigestCache(self.root / DIGESTS_DIR, writable=lambda: self.kind() == "store")

    # -- lookup -------------------------------------------------------------------------------------------
    def check(self, stage: str, key: str, *, full: bool = False) -> tuple[Entry | None, str]:
        """(entry, "") when the entry is valid, else (None, reason). ``full`` also verifies payload digests."""
        path = self.entry_dir(stage, key)
        if not path.is_dir():
            return None, "no cache entry"
        try:
            manifest = json.loads((path / "manifest.json").read_text())
        except FileNotFoundError:
            return None, "corrupt entry: manifest.json missing"
        except (OSError, ValueError) as exc:
            return None, f"corrupt entry: manifest.json unreadable ({type(exc).__name__})"
        if not isinstance(manifest, dict) or manifest.get("manifest_schema") != MANIFEST_SCHEMA:
            schema = manifest.get("manifest_schema") if isinstance(manifest, dict) else None
            return None, f"stale entry: manifest schema {schema} != {MANIFEST_SCHEMA}"
        if manifest.get("key") != key or manifest.get("stage") != stage:
            return None, "corrupt entry: manifest names another key"
        payload = manifest.get("payload", {})
        if not isinstance(payload, dict):
            return None, "corrupt entry: manifest payload is not a mapping"
        odd = _unlisted(path, payload)
        if odd:
            return None, f"refused entry: {odd} (an entry holds only the files its manifest lists)"
        for rel, info in payload.items():
            f = path / rel
            try:
                size = f.stat().st_size
            except OSError:
                return None, f"corrupt entry: payload {rel} missing"
            if size != info["size"]:
                return None, f"corrupt entry: payload {rel} has {size} bytes, manifest says {info['size']}"
            if full and raw_file_digest(f) != info["sha256"]:  # never the digest cache: this is verification
                return None, f"corrupt entry: payload {rel} digest mismatch"
        return Entry(stage, key, path, manifest), ""

    def load(self, entry: Entry, cls: type | None = None) -> Any:
        """The stored value, after verifying every payload digest (raises CorruptEntryError); ``cls``: its type
        (the stage's output dataclass; None: an arrays entry comes back as a dict of its fields)."""
        checked, reason = self.check(entry.stage, entry.key, full=True)
        if checked is None:
            raise CorruptEntryError(entry.stage, entry.key, reason)
        codec = CODECS.get(checked.manifest["codec"])
        if codec is None:  # an entry of an older engine (npz, image codecs): recomputed, never misread
            raise CorruptEntryError(entry.stage, entry.key, f"codec {checked.manifest['codec']!r} is not this "
                                                            "engine's")
        try:
            return codec.load(checked.path, checked.manifest.get("codec_meta", {}), cls)
        except (TypeError, ValueError, KeyError) as exc:  # fields that do not fit the stage's output type
            raise CorruptEntryError(entry.stage, entry.key, f"payload does not fit {getattr(cls, '__name__', cls)}: "
                                                            f"{exc}") from None

    # -- write --------------------------------------------------------------------------------------------
    def scratch_dir(self, stage: str) -> Path:
        """A fresh empty directory on the cache's filesystem (so a directory artifact moves in by rename)."""
        self.prepare_write()
        return owner.make_dir(self.root / stage, ".scratch-")

    def put(self, stage: str, key: str, value: Any, manifest: dict, *, replace: bool = False) -> tuple[Entry, bool]:
        """Store ``value`` with the codec named in ``manifest["codec"]``; returns (entry, this call won).

        ``manifest`` holds the key ingredients and timings; payload digests, schema and time are added here.
        ``replace`` (``--force``): an existing entry is swapped for this one once this one is complete.
        """
        import time

        self.prepare_write()
        tmp = owner.make_dir(self.root / stage, f".tmp-{key[:16]}-")
        try:
            t0 = time.perf_counter()
            codec_meta = CODECS[manifest["codec"]].save(value, tmp)
            _normal_modes(tmp)  # some writers (safetensors, mkdtemp inside stages) leave 0600/0700
            payload = {f.relative_to(tmp).as_posix(): {"sha256": raw_file_digest(f), "size": f.stat().st_size}
                       for f in sorted(tmp.rglob("*")) if f.is_file()}
            full = dict(manifest, manifest_schema=MANIFEST_SCHEMA, stage=stage, key=key, codec_meta=codec_meta,
                        payload=payload, created=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"))
            full.setdefault("timings", {})["save_s"] = round(time.perf_counter() - t0, 6)
            (tmp / "manifest.json").write_text(json.dumps(full, sort_keys=True, indent=1) + "\n")
            return self._publish(stage, key, tmp, replace)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise

    def _publish(self, stage: str, key: str, tmp: Path, replace: bool = False) -> tuple[Entry, bool]:
        final = self.entry_dir(stage, key)
        trash = None
        if replace and final.is_dir():  # the old entry goes aside only now, the new one is complete
            trash = final.parent / f".trash-{owner.token()}"
            try:
                os.rename(final, trash)
            except OSError:
                trash = None
        for _ in range(3):
            try:
                os.rename(tmp, final)  # atomic; fails when another run published first (non-empty target)
                if trash is not None:
                    shutil.rmtree(trash, ignore_errors=True)  # a kill before this leaves a .trash- to reap
                return Entry(stage, key, final, json.loads((final / "manifest.json").read_text())), True
            except OSError:
                existing, _reason = self.check(stage, key, full=True)
                if existing is not None:  # lost the race to a valid entry: use it, so both runs agree
                    shutil.rmtree(tmp, ignore_errors=True)
                    return existing, False
                self.discard(stage, key)  # corrupt entry in the way
        raise OSError(f"could not publish cache entry {final}")

    def discard(self, stage: str, key: str) -> None:
        """Remove an entry (renamed aside first, so readers never see a half-deleted entry)."""
        self.remove(self.entry_dir(stage, key))

    def remove(self, path: Path) -> None:
        """Rename ``path`` (inside this store) aside to a ``.trash-`` name, then delete it; StoreError when the
        store is not ours. A killed deletion leaves a ``.trash-`` leftover that :meth:`reap` finishes."""
        if self.kind() == "foreign":
            raise StoreError(self.not_ours())
        if self.root not in path.absolute().parents or not inside(path.parent, self.root):
            raise StoreError(f"refusing to delete {path}: it is outside the store {self.root} (a symlink leads out)")
        if not path.is_dir() or path.is_symlink():
            path.unlink(missing_ok=True)  # a link itself, never its target
            return
        trash = path.parent / f".trash-{owner.token()}"
        try:
            os.rename(path, trash)
        except FileNotFoundError:
            return
        except OSError:
            trash = path
        shutil.rmtree(trash, ignore_errors=True)  # rmtree never follows links inside

    # -- listing & run index ------------------------------------------------------------------------------
    def stages(self) -> list[str]:
        if not self.root.is_dir():
            return []
        return sorted(p.name for p in self.root.iterdir()
                      if p.is_dir() and not p.is_symlink() and _STAGE.match(p.name))

    def keys(self, stage: str) -> Iterator[str]:
        d = self.root / stage
        if d.is_dir():
            yield from sorted(p.name for p in d.iterdir() if p.is_dir() and _KEY.match(p.name))

    def unknown(self) -> Iterator[Path]:
        """Paths in the store that are not ours by name (never deleted; reported by status/doctor/clean)."""
        if not self.root.is_dir():
            return
        for top in sorted(self.root.iterdir()):
            if top.name == MARKER or (top.name.startswith(".") and top.name.endswith(".tmp")) \
                    or top.name.startswith(".probe-"):
                continue
            if top.name in (RUNS_DIR, DIGESTS_DIR) and top.is_dir():
                continue
            if top.is_dir() and not top.is_symlink() and _STAGE.match(top.name):
                for e in sorted(top.iterdir()):
                    if not ((_KEY.match(e.name) or e.name.startswith(LEFTOVER_PREFIXES)) and e.is_dir()):
                        yield e
                continue
            yield top

    def leftovers(self) -> Iterator[Path]:
        """Temporary, scratch and trash directories left by interrupted (or still running) runs."""
        for stage in self.stages():
            for p in (self.root / stage).iterdir():
                if p.name.startswith(LEFTOVER_PREFIXES):
                    yield p
        for d in (self.root, self.root / RUNS_DIR, self.root / DIGESTS_DIR):  # ".<name>.<token>.tmp", ".probe-*"
            if d.is_dir():
                yield from (p for p in d.iterdir() if p.name.startswith(".") and p.is_file()
                            and (p.name.endswith(".tmp") or p.name.startswith(".probe-")))

    def dead_leftovers(self) -> list[Path]:
        """The :meth:`leftovers` whose owner is gone (see :func:`owner.is_dead_leftover`)."""
        return [p for p in self.leftovers() if owner.is_dead_leftover(p)]

    def reap(self) -> list[Path]:
        """Remove dead leftovers (only in a store of ours; best effort, never raises); returns what went."""
        if self.kind() != "store":
            return []
        gone = []
        for p in self.dead_leftovers():
            try:
                shutil.rmtree(p) if p.is_dir() and not p.is_symlink() else p.unlink()
                gone.append(p)
            except OSError:
                continue
        return gone

    def record_run(self, image_digest: str, record: dict) -> None:
        self.prepare_write()
        atomic_write_text(self.root / RUNS_DIR / f"{image_digest}.json", json.dumps(record, sort_keys=True, indent=1))

    def last_run(self, image_digest: str) -> dict | None:
        try:
            data = json.loads((self.root / RUNS_DIR / f"{image_digest}.json").read_text())
        except (OSError, ValueError):
            return None
        return data if isinstance(data, dict) and isinstance(data.get("stages", {}), dict) else None

    def runs(self) -> list[dict]:
        d = self.root / RUNS_DIR
        out = []
        for f in sorted(d.glob("*.json")) if d.is_dir() else []:
            try:
                run = json.loads(f.read_text())
            except (OSError, ValueError):
                continue
            if isinstance(run, dict) and isinstance(run.get("stages"), dict):  # a hand-edited file is skipped
                run["stages"] = {s: k for s, k in run["stages"].items() if isinstance(s, str) and isinstance(k, str)}
                out.append(run)
        return out
