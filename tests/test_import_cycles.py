"""No import cycle in the package, lazy imports (inside a function) included (issue 26: canon/breeds ↔
canon/morphology ↔ canon/breed_table and synth/texture_coats ↔ synth/texture_coats_table were such cycles)."""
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


def _cycle(graph: dict[str, set[str]]) -> list[str]:
    """One import cycle of ``graph`` (module -> modules it imports) as [a, b, ..., a], or [] when there is none."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(m: str) -> list[str]:
        state[m] = 1
        path.append(m)
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                return path[path.index(d):] + [d]
            if d not in state and (found := visit(d)):
                return found
        state[m] = 2
        path.pop()
        return []

    for m in sorted(graph):
        if m not in state and (found := visit(m)):
            return found
    return []


def test_no_module_imports_back_into_an_importer():
    graph = {_module_name(p): _imported(p) for p in PKG.rglob("*.py")}
    graph = {m: {d for d in deps if d in graph and d != m} for m, deps in graph.items()}
    assert _cycle(graph) == [], f"import cycle: {' -> '.join(_cycle(graph))}"


def test_the_cycle_finder_finds_a_longer_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set(), "c": {"a", "b"}}) == []


def test_the_check_sees_a_lazy_import_back(tmp_path):
    """The detector itself: a function-level import back into the importer is found."""
    f = tmp_path / "m.py"
    f.write_text("import animallift.x\n\ndef f():\n    from animallift.y import z\n")
    assert {"animallift.x", "animallift.y", "animallift.y.z"} <= _imported(f)
