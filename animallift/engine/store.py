"""The content-addressed artifact store: ``<root>/<stage>/<key>/`` = ``manifest.json`` + payload files.

Writes are atomic: a stage's files go into a temporary directory beside the entry, the manifest (with the
sha256 and size of every payload file) is written last, and one ``rename`` publishes the entry. Concurrent
runs on one cache are safe: the first rename wins, a loser discards its copy and uses the winner's entry.
An entry without a readable manifest, or whose payload is missing, has the wrong size (checked on every
lookup) or the wrong digest (checked whenever the payload is loaded) is corrupt and gets recomputed.
"""
from __future__ import annotations

import datetime as _dt
import json
import os
import platform
import shutil
import sys
import tempfile
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

from animallift.engine.codecs import CODECS
from animallift.engine.errors import CorruptEntryError
from animallift.engine.keys import file_digest

MANIFEST_SCHEMA = 1
ENV_VAR = "PIPELINE_ARTIFACTS"
RUNS_DIR = "_runs"
_LIBS = ("numpy", "dask", "distributed", "torch", "safetensors", "OpenImageIO", "pxr")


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
    """Write ``text`` to ``path`` through a temporary file in the same directory and ``os.replace``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class Store:
    """Artifact store rooted at ``root`` (created on first write)."""

    def __init__(self, root: str | os.PathLike):
        self.root = Path(root).absolute()

    def entry_dir(self, stage: str, key: str) -> Path:
        return self.root / stage / key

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
        if manifest.get("manifest_schema") != MANIFEST_SCHEMA:
            return None, f"stale entry: manifest schema {manifest.get('manifest_schema')} != {MANIFEST_SCHEMA}"
        if manifest.get("key") != key or manifest.get("stage") != stage:
            return None, "corrupt entry: manifest names another key"
        for rel, info in manifest.get("payload", {}).items():
            f = path / rel
            try:
                size = f.stat().st_size
            except OSError:
                return None, f"corrupt entry: payload {rel} missing"
            if size != info["size"]:
                return None, f"corrupt entry: payload {rel} has {size} bytes, manifest says {info['size']}"
            if full and file_digest(f) != info["sha256"]:
                return None, f"corrupt entry: payload {rel} digest mismatch"
        return Entry(stage, key, path, manifest), ""

    def load(self, entry: Entry) -> Any:
        """The stored value, after verifying every payload digest (raises CorruptEntryError)."""
        checked, reason = self.check(entry.stage, entry.key, full=True)
        if checked is None:
            raise CorruptEntryError(entry.stage, entry.key, reason)
        return CODECS[checked.manifest["codec"]].load(checked.path, checked.manifest.get("codec_meta", {}))

    # -- write --------------------------------------------------------------------------------------------
    def scratch_dir(self, stage: str) -> Path:
        """A fresh empty directory on the cache's filesystem (so a directory artifact moves in by rename)."""
        parent = self.root / stage
        parent.mkdir(parents=True, exist_ok=True)
        return Path(tempfile.mkdtemp(prefix=".scratch-", dir=parent))

    def put(self, stage: str, key: str, value: Any, manifest: dict) -> tuple[Entry, bool]:
        """Store ``value`` with the codec named in ``manifest["codec"]``; returns (entry, this call won).

        ``manifest`` holds the key ingredients and timings; payload digests, schema and time are added here.
        """
        import time

        parent = self.root / stage
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".tmp-{key[:16]}-", dir=parent))
        try:
            t0 = time.perf_counter()
            codec_meta = CODECS[manifest["codec"]].save(value, tmp)
            payload = {f.relative_to(tmp).as_posix(): {"sha256": file_digest(f), "size": f.stat().st_size}
                       for f in sorted(tmp.rglob("*")) if f.is_file()}
            full = dict(manifest, manifest_schema=MANIFEST_SCHEMA, stage=stage, key=key, codec_meta=codec_meta,
                        payload=payload, created=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"))
            full.setdefault("timings", {})["save_s"] = round(time.perf_counter() - t0, 6)
            (tmp / "manifest.json").write_text(json.dumps(full, sort_keys=True, indent=1) + "\n")
            return self._publish(stage, key, tmp)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise

    def _publish(self, stage: str, key: str, tmp: Path) -> tuple[Entry, bool]:
        final = self.entry_dir(stage, key)
        for _ in range(3):
            try:
                os.rename(tmp, final)  # atomic; fails when another run published first (non-empty target)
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
        final = self.entry_dir(stage, key)
        trash = final.parent / f".trash-{uuid.uuid4().hex}"
        try:
            os.rename(final, trash)
        except FileNotFoundError:
            return
        shutil.rmtree(trash, ignore_errors=True)

    # -- listing & run index ------------------------------------------------------------------------------
    def stages(self) -> list[str]:
        if not self.root.is_dir():
            return []
        return sorted(p.name for p in self.root.iterdir() if p.is_dir() and not p.name.startswith(("_", ".")))

    def keys(self, stage: str) -> Iterator[str]:
        d = self.root / stage
        if d.is_dir():
            yield from sorted(p.name for p in d.iterdir() if p.is_dir() and not p.name.startswith("."))

    def leftovers(self) -> Iterator[Path]:
        """Temporary, scratch and trash directories left by interrupted runs."""
        for stage in self.stages():
            for p in (self.root / stage).iterdir():
                if p.name.startswith((".tmp-", ".scratch-", ".trash-")):
                    yield p

    def record_run(self, image_digest: str, record: dict) -> None:
        atomic_write_text(self.root / RUNS_DIR / f"{image_digest}.json", json.dumps(record, sort_keys=True, indent=1))

    def last_run(self, image_digest: str) -> dict | None:
        try:
            return json.loads((self.root / RUNS_DIR / f"{image_digest}.json").read_text())
        except (OSError, ValueError):
            return None

    def runs(self) -> list[dict]:
        d = self.root / RUNS_DIR
        out = []
        for f in sorted(d.glob("*.json")) if d.is_dir() else []:
            try:
                out.append(json.loads(f.read_text()))
            except (OSError, ValueError):
                continue
        return out
