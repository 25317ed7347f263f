"""Cache keys: sha256 of the canonical JSON of every ingredient of a stage's output (a Merkle chain).

Ingredients: stage, implementation, version, code digest (the stage module and its transitive ``animallift.*``
imports, source without comments/docstrings, and the bytes of the package data files those modules name:
:func:`code_digest`), the params dataclass as sorted JSON (file params
replaced by the digest of their bytes), the keys of the upstream stages (the input image enters as the sha256
of its file bytes) and the digests of declared files (model weights, configs). Paths, mtimes and live Python
objects never enter a key. Changing this recipe changes every key: bump KEY_SCHEMA and the golden-key test.
"""
from __future__ import annotations

import ast
import hashlib
import importlib.util
import json
import os
import sys
import time
from pathlib import Path
from typing import Any, Callable

from animallift.engine.errors import DeclarationError, SpecError

KEY_SCHEMA = 4  # 2: code digests follow the stage module's imports and hash normalised source; 3: and the
# package data files those modules name (canon/breeds.yaml, coat/candidate_curves.npz); 4: artifacts are the
# stages' typed output dataclasses (the arrays codec), not dicts of arrays or images
_CHUNK = 1 << 20
_memo: dict[tuple, Any] = {}
_RACY_S = 2.0  # a file modified this recently may change again within one mtime tick: never cache its digest


def canonical_json(obj: Any) -> str:
    """Deterministic JSON: sorted keys, no whitespace, UTF-8, NaN rejected."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


def sha256_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def raw_file_digest(path: str | os.PathLike) -> str:
    """sha256 of a file's bytes, read now (no cache: for verification)."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while chunk := fh.read(_CHUNK):
            h.update(chunk)
    return h.hexdigest()


def _ident(path: str | os.PathLike) -> tuple:
    st = os.stat(path)
    return (os.path.abspath(path), st.st_size, st.st_mtime_ns, st.st_ino, st.st_dev, st.st_ctime_ns)


class DigestCache:
    """Digests of files that do not change between runs (weights, checkpoints, source), kept in a folder of the
    artifacts store: one small JSON file per (kind, path) holding the file's identity — path, size, mtime_ns,
    inode, device, ctime_ns — and the value. A lookup whose identity differs in any field, a file modified in
    the last 2 s, an unreadable record: computed again from the bytes. A read-only store just recomputes.
    """

    def __init__(self, directory: str | os.PathLike | None, writable: Callable[[], bool] = lambda: True):
        self.directory = Path(directory) if directory else None
        self._writable_fn, self._writable = writable, None

    def get(self, path: str | os.PathLike, kind: str, compute: Callable[[Path], Any]) -> Any:
        ident = _ident(path)
        memo = (kind, ident)
        if memo in _memo:
            return _memo[memo]
        record = None
        if self.directory is not None:
            record = self.directory / f"{sha256_bytes(f'{kind}:{ident[0]}'.encode())[:32]}.json"
            try:
                data = json.loads(record.read_text())
                if data.get("ident") == list(ident) and data.get("kind") == kind:
                    _memo[memo] = data["value"]
                    return data["value"]
            except (OSError, ValueError, AttributeError, KeyError):
                pass
        value = compute(Path(path))
        if _ident(path) != ident:  # changed while reading: do not remember either version
            return value
        if time.time() - ident[2] / 1e9 > _RACY_S:
            _memo[memo] = value
            if record is not None and self._can_write():
                self._save(record, {"kind": kind, "ident": list(ident), "value": value})
        return value

    def _can_write(self) -> bool:
        if self._writable is None:
            self._writable = bool(self._writable_fn())
        return self._writable

    def _save(self, record: Path, data: dict) -> None:
        _save_json(record, data)  # read-only or full: the cache is an optimisation


_NO_CACHE = DigestCache(None)


def file_digest(path: str | os.PathLike, cache: DigestCache | None = None) -> str:
    """sha256 of a file's bytes, memoised per process (and in ``cache`` across processes) on the file's
    identity (path, size, mtime_ns, inode, device, ctime_ns)."""
    return (cache or _NO_CACHE).get(path, "sha256", raw_file_digest)


def tree_digest(path: str | os.PathLike, cache: DigestCache | None = None) -> str:
    """Digest of a file, or of a directory as sorted (relative path, file digest) pairs (hidden files skipped)."""
    p = Path(path)
    if p.is_file():
        return file_digest(p, cache)
    if not p.is_dir():
        raise SpecError(f"{p}: no such file or directory (needed for a cache key)")
    items = [(f.relative_to(p).as_posix(), file_digest(f, cache)) for f in sorted(p.rglob("*"))
             if f.is_file() and not any(part.startswith(".") for part in f.relative_to(p).parts)]
    return sha256_bytes(canonical_json(items).encode())


def module_source(dotted: str) -> Path:
    """The .py file of a module, or the directory of a package, located WITHOUT importing the module itself."""
    parts = dotted.split(".")
    head = ".".join(parts[:2])  # find_spec("a.b") imports only "a" (cheap); deeper levels are walked on disk
    try:
        spec = importlib.util.find_spec(head)
    except (ModuleNotFoundError, ValueError):  # ValueError: __main__ and other modules without a spec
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


FOLLOW = ("animallift",)
"""Top-level packages whose imports code digests follow (third-party code is versioned by the manifest's
library versions, not hashed)."""
NOT_FOLLOWED = ("animallift.engine",)
"""Imports not followed into code digests: the engine's own changes are versioned by KEY_SCHEMA and
MANIFEST_SCHEMA (a stage that depends on engine behaviour names the module in ``code=``)."""


def _strip_docstrings(tree: ast.AST) -> ast.AST:
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                    and isinstance(body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return tree


def _raw_imports(tree: ast.AST) -> list[list]:
    """A module's import statements, anywhere in the file (inside functions too), unresolved: ``["import",
    names]`` and ``["from", level, module or None, names]`` (JSON, so the code-facts cache can hold them)."""
    out: list[list] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.append(["import", [a.name for a in node.names]])
        elif isinstance(node, ast.ImportFrom):
            out.append(["from", node.level, node.module, [a.name for a in node.names]])
    return out


def _resolve_imports(raw: list[list], module: str, is_package: bool) -> list[str]:
    """Dotted names the statements of :func:`_raw_imports` import (``from a import b`` gives a.b and a;
    relative imports resolved against ``module``)."""
    out: list[str] = []
    package = module if is_package else module.rpartition(".")[0]
    for entry in raw:
        if entry[0] == "import":
            out += entry[1]
            continue
        _, level, mod, names = entry
        if level:
            base = package.split(".")
            base = base[:len(base) - (level - 1)] if level > 1 else base
            prefix = ".".join(base + ([mod] if mod else []))
        else:
            prefix = mod or ""
        out.append(prefix)
        out += [f"{prefix}.{a}" for a in names if a != "*"]
    return out


def _imports(tree: ast.AST, module: str, is_package: bool) -> list[str]:
    """Dotted names a module imports (``from a import b`` gives a.b and a; relative imports resolved),
    anywhere in the file — inside functions too."""
    return _resolve_imports(_raw_imports(tree), module, is_package)


FACTS_VERSION = 1
"""Version of :func:`_source_facts`' recipe: bump it when a fact's definition changes (the on-disk code-facts
cache is keyed on it and on the source bytes)."""


def _source_facts(src: bytes) -> dict:
    """What the code digests need from one .py file's bytes, from ONE parse: ``source`` (sha256 of
    ``ast.unparse`` of the module without docstrings; the raw bytes' sha256 when it does not parse),
    ``imports`` (:func:`_raw_imports`) and ``paths`` (:func:`_path_constants`, docstrings not counted)."""
    try:
        tree = ast.parse(src)
    except (SyntaxError, ValueError):
        return {"source": sha256_bytes(src), "imports": [], "paths": [], "parsed": False}
    tree = _strip_docstrings(tree)  # imports are statements: stripping docstrings leaves them all
    return {"source": sha256_bytes(ast.unparse(tree).encode()), "imports": _raw_imports(tree),
            "paths": sorted(_path_constants(tree)), "parsed": True}


def facts_dir() -> Path | None:
    """Where the code facts of source files are kept across processes and artifacts stores:
    ``$ANIMALLIFT_CODE_FACTS`` when set (``off``: nowhere), else ``$ANIMALLIFT_CACHE/code-facts`` (default
    ~/.cache/animallift, where the template cache is too)."""
    chosen = os.environ.get("ANIMALLIFT_CODE_FACTS")
    if chosen:
        return None if chosen == "off" else Path(chosen)
    root = os.environ.get("ANIMALLIFT_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "animallift")
    return Path(root) / "code-facts"


def _facts(path: Path) -> dict:
    """:func:`_source_facts` of a file, memoised per process and on disk (:func:`facts_dir`) by the sha256 of
    its bytes and FACTS_VERSION: a fresh artifacts store does not parse the sources again, and an edited file
    has new bytes, so a stale entry cannot be read. An unreadable or unwritable cache only costs the parse."""
    src = Path(path).read_bytes()
    key = sha256_bytes(b"code-facts-v%d:" % FACTS_VERSION + src)
    memo = ("facts", key)
    if memo in _memo:
        return _memo[memo]
    folder = facts_dir()
    record = folder / key[:2] / f"{key}.json" if folder is not None else None
    facts = None
    if record is not None:
        try:
            data = json.loads(record.read_text())
            if isinstance(data, dict) and set(data) == {"source", "imports", "paths", "parsed"}:
                facts = data
        except (OSError, ValueError):
            pass
    if facts is None:
        facts = _source_facts(src)
        if record is not None:
            _save_json(record, facts)
    _memo[memo] = facts
    return facts


def _save_json(record: Path, data: dict) -> None:
    """Atomic write of a cache record (temp file + os.replace); a failure is silent: caches are optional."""
    from animallift.engine.owner import token

    tmp = record.parent / f".{record.name}.{token()}.tmp"
    try:
        record.parent.mkdir(parents=True, exist_ok=True)
        with open(tmp, "x") as fh:
            fh.write(canonical_json(data))
        os.replace(tmp, record)
    except OSError:
        try:
            tmp.unlink(missing_ok=True)
        except OSError:
            pass


def _normalised_digest(path: Path) -> str:
    """sha256 of ``ast.unparse`` of the module without docstrings (comments and layout vanish too); the raw
    bytes when the file does not parse."""
    return _facts(path)["source"]


def _module_file(dotted: str) -> tuple[Path, bool] | None:
    """(file, is_package) of a module, or None when ``dotted`` is not a module (e.g. a class name); memoised
    per process and import path (every stage's closure visits the same modules)."""
    memo = ("module", dotted, tuple(sys.path))
    if memo not in _memo:
        try:
            target = module_source(dotted)
            _memo[memo] = (target / "__init__.py", True) if target.is_dir() else (target, False)
        except DeclarationError:
            _memo[memo] = None
    return _memo[memo]


DATA_SUFFIXES = (".yaml", ".yml", ".json", ".npz", ".npy", ".csv", ".tsv", ".txt", ".safetensors", ".png", ".exr",
                 ".onnx")
"""Suffixes of package data files. A module reads a data file when its code holds a string constant naming it
(``Path(__file__).with_name("breeds.yaml")``) or a ``/``-joined chain of constants ending in one
(``resources.files("animallift") / "weights" / "u2netp" / "u2netp.onnx"``), relative to the module's folder or
to one of the packages above it: that file's bytes count in the module's code digest."""


def _path_constants(tree: ast.AST) -> set[str]:
    """Relative paths a module's code spells: string constants, and ``a / "b" / "c"`` chains joined."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and len(node.value) < 200:
            out.add(node.value)
        elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div):
            parts, cur = [], node
            while isinstance(cur, ast.BinOp) and isinstance(cur.op, ast.Div) \
                    and isinstance(cur.right, ast.Constant) and isinstance(cur.right.value, str):
                parts.insert(0, cur.right.value)
                cur = cur.left
            if parts:
                out.add("/".join(parts))
    return {c for c in out if c.lower().endswith(DATA_SUFFIXES)}


def _data_names(path: Path) -> list[str]:
    """Package data files ``path``'s code names (docstrings do not count): paths relative to its folder
    (``../weights/x.onnx`` for a file in a package above it)."""
    facts = _facts(path)
    if not facts["parsed"]:
        return []
    here = path.parent.resolve()
    bases = [here] + [p for p in here.parents if (p / "__init__.py").is_file()]  # the packages above it
    out = set()
    for const in facts["paths"]:
        for base in bases:
            target = (base / const).resolve()
            if bases[-1] in target.parents and target.is_file():
                out.add(os.path.relpath(target, here).replace(os.sep, "/"))
                break
    return sorted(out)


def data_files(modules: dict[str, Path], cache: DigestCache | None = None) -> dict[str, Path]:
    """``"module:relative/data.file"`` -> path for the package data files ``modules`` (module -> file) name."""
    found = {}
    for name, path in modules.items():
        names = (cache or _NO_CACHE).get(path, "data-names-v2", _data_names)
        for rel in names:
            found[f"{name}:{rel}"] = (path.parent / rel).resolve()
    return found


def code_closure(roots: tuple[str, ...], cache: DigestCache | None = None) -> dict[str, Path]:
    """Module -> file for ``roots`` and every ``animallift.*`` module they import, transitively (parent
    packages' ``__init__`` included: importing a submodule runs them). :data:`NOT_FOLLOWED` is left out."""
    found: dict[str, Path] = {}
    todo = list(roots)
    while todo:
        name = todo.pop()
        if name in found or any(name == p or name.startswith(p + ".") for p in NOT_FOLLOWED):
            continue
        located = _module_file(name)
        if located is None:
            continue
        path, is_pkg = located
        found[name] = path
        parts = name.split(".")
        todo += [".".join(parts[:i]) for i in range(1, len(parts))]
        imports = (cache or _NO_CACHE).get(path, f"imports-v1:{name}",
                                           lambda p: _resolve_imports(_facts(p)["imports"], name, is_pkg))
        todo += [m for m in imports if any(m == f or m.startswith(f + ".") for f in FOLLOW)]
    return found


def source_digest(path: Path, cache: DigestCache | None = None) -> str:
    """Digest of a .py file's normalised source: comments, docstrings and layout do not count."""
    return (cache or _NO_CACHE).get(path, "source-v1", _normalised_digest)


def code_digest(modules: tuple[str, ...], roots: tuple[str, ...] = (),
                cache: DigestCache | None = None) -> tuple[str, dict[str, str]]:
    """(digest, {module or package/relative file: source digest; "module:data file": digest of its bytes}).

    ``roots`` (a stage's own module) count with their transitive ``animallift.*`` imports
    (:func:`code_closure`) and the package data files those modules name (:func:`data_files`: an edit to
    ``canon/breeds.yaml`` changes the keys of exactly the stages whose code imports canon/breeds.py); each of ``modules`` (a declaration's ``code=`` extras) counts as named — a package
    with every .py below it — plus its imports. The mapping goes in the manifest (``explain`` names the
    changed files). Source is hashed without comments and docstrings (:func:`source_digest`).
    """
    files: dict[str, str] = {}
    for dotted in modules:
        target = module_source(dotted)
        if target.is_dir():
            for f in sorted(target.rglob("*.py")):
                if "__pycache__" not in f.parts:
                    files[f"{dotted}/{f.relative_to(target).as_posix()}"] = source_digest(f, cache)
        else:
            files[dotted] = source_digest(target, cache)
    closure = code_closure(tuple(roots) + tuple(modules), cache)
    for name, path in closure.items():
        files.setdefault(name, source_digest(path, cache))
    for name, path in data_files(closure, cache).items():  # data the code reads: its bytes, like the weights
        files[name] = file_digest(path, cache)
    return sha256_bytes(canonical_json(dict(sorted(files.items()))).encode()), dict(sorted(files.items()))


def key_ingredients(*, stage: str, implementation: str, version: str, code: str, params: dict,
                    upstream: dict[str, str], files: dict[str, str]) -> dict:
    """The JSON object whose canonical form is hashed; also stored verbatim in the entry's manifest."""
    return {"schema": KEY_SCHEMA, "stage": stage, "implementation": implementation, "version": version,
            "code": code, "params": params, "upstream": dict(sorted(upstream.items())),
            "files": dict(sorted(files.items()))}


def key_of(ingredients: dict) -> str:
    """64-hex-digit sha256 of the canonical JSON of ``ingredients``."""
    return sha256_bytes(canonical_json(ingredients).encode())
