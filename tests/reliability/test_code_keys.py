"""Cache keys that cover the code: each stage's code digest follows the transitive imports of its module
(inside functions too, relative imports, packages), source without comments/docstrings; file digests come
from a cache in the store keyed on the file's identity; the graph uses dask's public graph format."""
from __future__ import annotations

import os
import sys
import textwrap
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def fakepkg(tmp_path, monkeypatch):
    """animallift_fake/{__init__,stage,a,b,sub/__init__,sub/c,unused}.py on sys.path (not under the repo)."""
    pkg = tmp_path / "animallift_fake"
    (pkg / "sub").mkdir(parents=True)
    files = {
        "__init__.py": "",
        "stage.py": "def fn():\n    from animallift_fake import a  # imported inside a function\n    return a.x\n",
        "a.py": "from .b import y\nfrom .sub import c\nx = y + c.z\n",
        "b.py": '"""doc of b."""\n# a comment\ny = 1\n',
        "sub/__init__.py": "",
        "sub/c.py": "import animallift_fake.b as bb\nz = 2\n",
        "unused.py": "w = 3\n",
    }
    for rel, text in files.items():
        (pkg / rel).write_text(text)
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in [m for m in sys.modules if m.split(".")[0] == "animallift_fake"]:
        monkeypatch.delitem(sys.modules, name)  # an earlier test's copy lives elsewhere
    monkeypatch.setattr("animallift.engine.keys.FOLLOW", ("animallift", "animallift_fake"))
    return pkg


def _digest(**kw):
    from animallift.engine import keys

    keys._memo.clear()
    return keys.code_digest((), roots=("animallift_fake.stage",), **kw)


def _touch_later(path: Path, text: str) -> None:
    path.write_text(text)
    t = time.time() + 5  # a new mtime even on coarse clocks
    os.utime(path, (t, t))


def test_closure_follows_function_level_relative_and_package_imports(fakepkg):
    digest, files = _digest()
    assert set(files) == {"animallift_fake", "animallift_fake.stage", "animallift_fake.a", "animallift_fake.b",
                          "animallift_fake.sub", "animallift_fake.sub.c"}


def test_edit_in_a_transitive_import_changes_the_digest(fakepkg):
    d0, _ = _digest()
    _touch_later(fakepkg / "sub" / "c.py", "import animallift_fake.b as bb\nz = 3\n")
    assert _digest()[0] != d0


def test_comment_and_docstring_edits_do_not(fakepkg):
    d0, _ = _digest()
    _touch_later(fakepkg / "b.py", '"""another doc."""\n# another comment\n\ny = 1  # trailing\n')
    assert _digest()[0] == d0
    _touch_later(fakepkg / "b.py", "y = 2\n")
    assert _digest()[0] != d0


def test_unimported_module_does_not_count(fakepkg):
    d0, _ = _digest()
    _touch_later(fakepkg / "unused.py", "w = 4\n")
    assert _digest()[0] == d0


def test_code_facts_cache_serves_a_fresh_store_and_follows_edits(fakepkg, tmp_path, monkeypatch):
    """A new artifacts store in a new process does not parse the sources again (the facts are kept by the
    sha256 of the bytes); an edit parses that file again; ANIMALLIFT_CODE_FACTS=off keeps nothing."""
    from animallift.engine import keys
    from animallift.engine.keys import DigestCache

    monkeypatch.delenv("ANIMALLIFT_CODE_FACTS", raising=False)
    monkeypatch.setenv("ANIMALLIFT_CACHE", str(tmp_path / "cache"))
    parsed = []
    real = keys._source_facts
    monkeypatch.setattr(keys, "_source_facts", lambda src: parsed.append(src) or real(src))
    d0, files = _digest(cache=DigestCache(tmp_path / "store1"))
    n = len(parsed)
    assert n == len({(fakepkg / "__init__.py").read_bytes()} | {p.read_bytes() for p in fakepkg.rglob("*.py")
                                                                 if p.name != "unused.py"})
    assert _digest(cache=DigestCache(tmp_path / "store2")) == (d0, files) and len(parsed) == n
    record = next((tmp_path / "cache" / "code-facts").rglob("*.json"))
    record.write_text("{not json")  # an unreadable record is parsed again, same digest
    assert _digest(cache=DigestCache(tmp_path / "store3"))[0] == d0 and len(parsed) == n + 1
    _touch_later(fakepkg / "b.py", "y = 5\n")
    assert _digest(cache=DigestCache(tmp_path / "store4"))[0] != d0 and len(parsed) == n + 2
    monkeypatch.setenv("ANIMALLIFT_CODE_FACTS", "off")
    _digest()
    assert len(parsed) == 2 * n + 2


def test_code_digests_match_the_one_parse_recipe_on_the_real_stages(monkeypatch):
    """The facts cache changes no key: each file's source digest equals the documented recipe (ast.unparse
    of the module without docstrings) and its imports equal those of the unstripped tree."""
    import ast

    from animallift.engine import keys
    monkeypatch.setenv("ANIMALLIFT_CODE_FACTS", "off")
    keys._memo.clear()
    closure = keys.code_closure(("animallift.stages.usd_export", "animallift.stages.recognize"))
    assert len(closure) > 20
    for name, path in closure.items():
        src = path.read_bytes()
        assert keys.source_digest(path) == keys.sha256_bytes(
            ast.unparse(keys._strip_docstrings(ast.parse(src))).encode()), name
        is_pkg = path.name == "__init__.py"
        assert keys._resolve_imports(keys._facts(path)["imports"], name, is_pkg) == \
            keys._imports(ast.parse(src), name, is_pkg), name


def test_real_stages_cover_the_modules_the_issue_named():
    """usd_export used to omit animallift.fur, the model stages animallift.imaging."""
    from animallift.engine.keys import code_digest
    from animallift.engine.stage import default_registry

    reg = default_registry()
    usd = code_digest(reg.get("usd_skel_export").code, roots=("animallift.stages.usd_export",))[1]
    assert {"animallift.fur.strand_rebuild", "animallift.imaging", "animallift.usd.asset"} <= set(usd)
    enc = code_digest(reg.get("model_encode").code, roots=("animallift.stages.encode",))[1]
    assert {"animallift.imaging", "animallift.stages._model", "animallift.model.checkpoint",
            "animallift.canon.template"} <= set(enc)
    assert not any(k.startswith("animallift.engine") for k in enc)  # versioned by KEY_SCHEMA instead


def test_model_config_is_not_in_the_key_when_a_checkpoint_is_set(tmp_path):
    """Editing train.lr in the config must not invalidate stages that load a checkpoint."""
    from animallift.engine.plan import stage_keys
    from animallift.engine.spec import load_spec
    from animallift.engine.stage import ImageInput

    cfg = tmp_path / "c.yaml"
    cfg.write_text((ROOT / "configs" / "cpu.yaml").read_text())
    img = ImageInput("/x.png", "ab" * 32)
    model_stages = [n for n, st in load_spec(ROOT / "pipeline.yaml").stages.items()
                    if hasattr(st.params, "checkpoint")]
    sets = [f"{s}.config={cfg}" for s in model_stages]

    def keys(extra=()):  # the ingredients a config could enter (not the code digest: others edit code now)
        spec = load_spec(ROOT / "pipeline.yaml", overrides=sets + list(extra))
        return {n: (ing["files"], ing["params"]) for n, (_, ing, _) in stage_keys(spec, img).items()
                if n in model_stages}
    k0 = keys()
    _touch_later(cfg, cfg.read_text() + "\n# edited\n")
    cfg.write_text(cfg.read_text().replace("lr:", "lr: 0.5 #"))
    os.utime(cfg, (time.time() + 9, time.time() + 9))
    assert keys() == k0
    assert keys([f"{s}.init_seed=7" for s in model_stages]) == k0  # unused with a checkpoint too
    random_init = [f"{s}.checkpoint=" for s in model_stages]
    k1 = keys(random_init)
    cfg.write_text(cfg.read_text() + "\n# again\n")
    os.utime(cfg, (time.time() + 20, time.time() + 20))
    assert keys(random_init) != k1  # without a checkpoint the config is the model: it counts


def test_digest_cache_in_the_store_skips_rehashing(tmp_path, monkeypatch):
    from animallift.engine import keys
    from animallift.engine.keys import DigestCache, file_digest

    f = tmp_path / "w.bin"
    f.write_bytes(os.urandom(1 << 16))
    old = time.time() - 60
    os.utime(f, (old, old))
    calls = []
    real = keys.raw_file_digest
    monkeypatch.setattr(keys, "raw_file_digest", lambda p: calls.append(p) or real(p))
    cache = DigestCache(tmp_path / "store" / "_digests")
    d = file_digest(f, cache)
    keys._memo.clear()  # a new process: only the store remembers
    assert file_digest(f, cache) == d and len(calls) == 1
    f.write_bytes(os.urandom(1 << 16))  # same size, new bytes, new mtime/ctime
    os.utime(f, (old + 1, old + 1))
    keys._memo.clear()
    assert file_digest(f, cache) == real(f) != d and len(calls) == 2
    keys._memo.clear()
    recent = tmp_path / "new.bin"
    recent.write_bytes(b"x")  # modified just now: could change again within one mtime tick, never cached
    file_digest(recent, cache)
    keys._memo.clear()
    file_digest(recent, cache)
    assert calls.count(recent) == 2


def test_engine_uses_public_dask_api():
    for f in (ROOT / "animallift" / "engine").glob("*.py"):
        assert "dask._" not in f.read_text(), f
