"""No two modules of the package import each other, lazily (inside a function) or not (issue 26: canon/breeds ↔
canon/morphology ↔ canon/breed_table and synth/texture_coats ↔ synth/texture_coats_table were such pairs)."""
from __future__ import annotations

import ast
from pathlib import Path

import animallift

PKG = Path(animallift.__file__).resolve().parent


def _module_name(path: Path) -> str:
    name = ".".join(path.relative_to(PKG.parent).with_suffix("").parts)
    return name.removesuffix(".__init__")


def _imported(path: Path) -> set[str]:
    """Every module ``path`` names in an import anywhere in its body (``from a import b`` names a and a.b)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out |= {node.module} | {f"{node.module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
    return out


def test_no_two_modules_import_each_other():
    graph = {_module_name(p): _imported(p) for p in PKG.rglob("*.py")}
    mutual = sorted({tuple(sorted((a, b))) for a, deps in graph.items() for b in deps
                     if b != a and a in graph.get(b, ())})
    assert not mutual, f"modules importing each other: {mutual}"


def test_the_check_sees_a_lazy_import_back(tmp_path):
    """The detector itself: a function-level import back into the importer is found."""
    f = tmp_path / "m.py"
    f.write_text("import animallift.x\n\ndef f():\n    from animallift.y import z\n")
    assert {"animallift.x", "animallift.y", "animallift.y.z"} <= _imported(f)
