"""The committed candidate-curve table is fresh and holds exactly what painting the candidates gives."""
import ast
from pathlib import Path

import numpy as np

from animallift.canon.template import load_template
from animallift.coat import candidates as C
from animallift.coat.photo_coat import _candidates

PKG = Path(C.__file__).resolve().parents[1]


def test_table_is_fresh_regenerate_with_pipeline_precompute():
    t = load_template()
    with np.load(C.TABLE, allow_pickle=False) as z:
        assert str(z["digest"]) == C.digest(t), "stale: run `pipeline precompute` (or python -m animallift.coat.candidates)"
    assert len(C.stored(t)) == 441


def test_stored_curves_equal_freshly_painted_ones():
    t = load_template()
    table = C.stored(t)
    for species, breed in (("cat", "tabby"), ("dog", "pug"), ("lion", "lion")):
        for k in (0, 2):
            s = C.candidate_seed(breed, k)
            assert np.array_equal(table[(species, breed, s)], C.paint_curves(t, species, breed, s))


def test_non_default_seed_is_painted_not_looked_up():
    t = load_template()
    ids, curves = _candidates(t, "cat", ("tabby",), 1, 7)
    assert ids == (("tabby", C.candidate_seed("tabby", 0, 7)),)
    assert np.array_equal(curves[0], C.paint_curves(t, "cat", "tabby", ids[0][1]))


def _imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return {m for m in out if m.startswith("animallift.")}


def test_digest_sources_cover_the_coat_code_imports():
    covered = {p.resolve() for p in C.source_files()}
    todo, seen = ["animallift.synth.texture", "animallift.coat.curves"], set()
    while todo:
        mod = todo.pop()
        if mod in seen:
            continue
        seen.add(mod)
        rel = mod.split(".", 1)[1].replace(".", "/")
        path = PKG / f"{rel}.py" if (PKG / f"{rel}.py").is_file() else PKG / rel / "__init__.py"
        if not path.is_file() or path.name == "__init__.py" and mod in ("animallift.coat", "animallift.synth"):
            continue
        assert path.resolve() in covered, f"{mod} feeds the coat but is not in candidates.SOURCES"
        todo += sorted(_imports(path) - {"animallift.coat.candidates"})
