"""Cache keys: sha256 of the canonical JSON of every ingredient of a stage's output (a Merkle chain).

Ingredients: stage, implementation, version, code digest, the params dataclass as sorted JSON (file params
replaced by the digest of their bytes), the keys of the upstream stages (the input image enters as the sha256
of its file bytes) and the digests of declared files (model weights, configs). Paths, mtimes and live Python
objects never enter a key. Changing this recipe changes every key: bump KEY_SCHEMA and the golden-key test.
"""
from __future__ import annotations

import hashlib
import importlib.util
import json
import os
from pathlib import Path
from typing import Any

from animallift.engine.errors import DeclarationError, SpecError

KEY_SCHEMA = 1
_CHUNK = 1 << 20
_file_cache: dict[tuple[str, int, int], str] = {}


def canonical_json(obj: Any) -> str:
    """Deterministic JSON: sorted keys, no whitespace, UTF-8, NaN rejected."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


def sha256_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def file_digest(path: str | os.PathLike) -> str:
    """sha256 of a file's bytes (memoised per process on path, size and mtime_ns)."""
    st = os.stat(path)
    memo = (os.path.abspath(path), st.st_size, st.st_mtime_ns)
    if memo not in _file_cache:
        h = hashlib.sha256()
        with open(path, "rb") as fh:
            while chunk := fh.read(_CHUNK):
                h.update(chunk)
        _file_cache[memo] = h.hexdigest()
    return _file_cache[memo]


def tree_digest(path: str | os.PathLike) -> str:
    """Digest of a file, or of a directory as sorted (relative path, file digest) pairs (hidden files skipped)."""
    p = Path(path)
    if p.is_file():
        return file_digest(p)
    if not p.is_dir():
        raise SpecError(f"{p}: no such file or directory (needed for a cache key)")
    items = [(f.relative_to(p).as_posix(), file_digest(f)) for f in sorted(p.rglob("*"))
             if f.is_file() and not any(part.startswith(".") for part in f.relative_to(p).parts)]
    return sha256_bytes(canonical_json(items).encode())


def module_source(dotted: str) -> Path:
    """The .py file of a module, or the directory of a package, located WITHOUT importing the module itself."""
    parts = dotted.split(".")
    head = ".".join(parts[:2])  # find_spec("a.b") imports only "a" (cheap); deeper levels are walked on disk
    try:
        spec = importlib.util.find_spec(head)
    except ModuleNotFoundError:
        spec = None
    if spec is None or spec.origin is None:
        raise DeclarationError(f"code module {dotted!r}: {head!r} not found")
    locations = list(spec.submodule_search_locations or [])
    target = Path(spec.origin).parent if locations else Path(spec.origin)
    for part in parts[2:]:
        for loc in locations:
            pkg, mod = Path(loc) / part, Path(loc) / f"{part}.py"
            if (pkg / "__init__.py").is_file():
                locations, target = [str(pkg)], pkg
                break
            if mod.is_file():
                locations, target = [], mod
                break
        else:
            raise DeclarationError(f"code module {dotted!r} not found")
    return target


def code_digest(modules: tuple[str, ...]) -> tuple[str, dict[str, str]]:
    """(digest, {module or module/relative file: sha256}) over the source of ``modules``.

    A package counts with every .py below it, so editing any file of ``animallift.model`` changes the key of
    the stages that declare it. The mapping goes in the manifest (``explain`` names the changed files).
    """
    files: dict[str, str] = {}
    for dotted in modules:
        target = module_source(dotted)
        if target.is_dir():
            for f in sorted(target.rglob("*.py")):
                if "__pycache__" not in f.parts:
                    files[f"{dotted}/{f.relative_to(target).as_posix()}"] = file_digest(f)
        else:
            files[dotted] = file_digest(target)
    return sha256_bytes(canonical_json(files).encode()), files


def key_ingredients(*, stage: str, implementation: str, version: str, code: str, params: dict,
                    upstream: dict[str, str], files: dict[str, str]) -> dict:
    """The JSON object whose canonical form is hashed; also stored verbatim in the entry's manifest."""
    return {"schema": KEY_SCHEMA, "stage": stage, "implementation": implementation, "version": version,
            "code": code, "params": params, "upstream": dict(sorted(upstream.items())),
            "files": dict(sorted(files.items()))}


def key_of(ingredients: dict) -> str:
    """64-hex-digit sha256 of the canonical JSON of ``ingredients``."""
    return sha256_bytes(canonical_json(ingredients).encode())
