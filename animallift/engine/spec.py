"""Parse and validate pipeline.yaml into a :class:`PipelineSpec` before anything runs.

Schema (version 1)::

    version: 1
    stages:
      <stage>:                      # a DAG node name known to the registry (encode, geometry, ...)
        implementation: <name>      # registry name; swapping an implementation is this one line
        inputs: [<stage>|image, ...]   # or a mapping {input name: source}
        params: {<field>: <value>}  # fields of the implementation's params dataclass; omitted -> default

Every problem is a :class:`SpecError` naming its YAML path (``stages.texture_flow.params.cfg_scale``) with a
"did you mean" where a close name exists. ``--set stage.param=value`` overrides are checked the same way.
"""
from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from animallift.engine.errors import SpecError, did_you_mean
from animallift.engine.params import build_params, file_fields, replace_param
from animallift.engine.stage import IMAGE, Registry, StageDecl, default_registry
from animallift.engine.yaml_safe import load_limited

SCHEMA_VERSION = 1
_TOP = ("version", "stages")
_STAGE_KEYS = ("implementation", "inputs", "params")


@dataclass(frozen=True)
class StageSpec:
    """One configured DAG node: inputs maps input name -> source (a stage name or ``image``)."""

    name: str
    implementation: str
    inputs: dict[str, str]
    params: Any
    decl: StageDecl


@dataclass(frozen=True)
class PipelineSpec:
    """A validated pipeline; ``stages`` is in topological order (inputs before their consumers)."""

    version: int
    stages: dict[str, StageSpec]
    source: str

    def order(self) -> list[str]:
        return list(self.stages)

    def upstream(self, name: str) -> set[str]:
        """All stages ``name`` depends on, transitively (excluding ``name``)."""
        out, todo = set(), [name]
        while todo:
            for src in self.stages[todo.pop()].inputs.values():
                if src != IMAGE and src not in out:
                    out.add(src)
                    todo.append(src)
        return out

    def downstream(self, name: str) -> set[str]:
        """All stages that depend on ``name``, transitively (excluding ``name``)."""
        return {s for s in self.stages if name in self.upstream(s)}

    def consumers(self, name: str) -> list[str]:
        return [s for s, st in self.stages.items() if name in st.inputs.values()]

    def sinks(self) -> list[str]:
        return [s for s in self.stages if not self.consumers(s)]

    def check_stage(self, name: str, flag: str) -> str:
        if name not in self.stages:
            raise SpecError(f"{flag} {name}: unknown stage{did_you_mean(name, self.stages)}; "
                            f"stages: {', '.join(self.stages)}")
        return name


def default_pipeline_path() -> Path:
    """./pipeline.yaml when present, else the one shipped beside the package (editable installs)."""
    here = Path("pipeline.yaml")
    if here.is_file():
        return here
    return Path(__file__).resolve().parents[2] / "pipeline.yaml"


def load_spec(path: str | os.PathLike | None = None, *, registry: Registry | None = None,
              overrides: tuple[str, ...] | list[str] = ()) -> PipelineSpec:
    """Read, parse and validate a pipeline file (default: :func:`default_pipeline_path`)."""
    path = Path(path) if path else default_pipeline_path()
    try:
        text = path.read_text()
    except OSError as exc:
        raise SpecError(f"{path}: cannot read pipeline file ({exc.strerror}); pass --pipeline FILE") from None
    data = load_limited(text, str(path))
    return parse_spec(data, registry=registry, source=str(path), overrides=overrides)


def parse_spec(data: Any, *, registry: Registry | None = None, source: str = "pipeline.yaml",
               overrides: tuple[str, ...] | list[str] = ()) -> PipelineSpec:
    """Validate already-loaded YAML data; see the module docstring for the schema."""
    reg = registry if registry is not None else default_registry()
    if not isinstance(data, dict):
        raise SpecError(f"{source}: expected a mapping with keys {', '.join(_TOP)}")
    for k in data:
        if k not in _TOP:
            raise SpecError(f"{k}: unknown top-level key{did_you_mean(k, _TOP)}; allowed: {', '.join(_TOP)}")
    version = data.get("version")
    if version != SCHEMA_VERSION or isinstance(version, bool):
        raise SpecError(f"version: expected {SCHEMA_VERSION}, got {version!r}; this AnimalLift reads pipeline "
                        f"schema version {SCHEMA_VERSION}")
    raw_stages = data.get("stages")
    if not isinstance(raw_stages, dict) or not raw_stages:
        raise SpecError("stages: expected a non-empty mapping of stage name -> {implementation, inputs, params}")

    known_stages = reg.stages()
    base_dir = Path(source).absolute().parent  # relative file params in YAML are relative to the YAML file
    for name in raw_stages:  # names first: a misspelt stage is reported as such, not as a bad input elsewhere
        if name not in known_stages:
            raise SpecError(f"stages.{name}: unknown stage{did_you_mean(name, known_stages)}; "
                            f"known stages: {', '.join(known_stages)}")
    stages: dict[str, StageSpec] = {}
    for name, raw in raw_stages.items():
        stages[name] = _parse_stage(str(name), raw, raw_stages, reg, known_stages, base_dir)
    for text in overrides:
        stage, field, value = parse_override(text)
        if stage not in stages:
            raise SpecError(f"--set {text}: unknown stage {stage!r}{did_you_mean(stage, stages)}")
        st = stages[stage]
        new = absolute_files(replace_param(st.params, field, value, f"--set {stage}.{field}"), Path.cwd())
        stages[stage] = StageSpec(st.name, st.implementation, st.inputs, new, st.decl)
    _check_input_types(stages)
    return PipelineSpec(SCHEMA_VERSION, _topological(stages), source)


def _check_input_types(stages: dict[str, StageSpec]) -> None:
    """SpecError when an input is bound to a stage whose output type is not the one the input's parameter is
    annotated with (e.g. usd_export's ``texture: Texture`` bound to a stage that gives a ``Geometry``)."""
    for name, st in stages.items():
        types = dict(zip(st.decl.inputs, st.decl.input_types))
        for inp, src in st.inputs.items():
            want = types.get(inp)
            if src == IMAGE or not isinstance(want, type):
                continue
            got = stages[src].decl.output
            if not (isinstance(got, type) and issubclass(got, want)):
                raise SpecError(f"stages.{name}.inputs.{inp}: stage {src!r} gives {got.__name__}, but "
                                f"{st.implementation!r} takes {want.__name__} there; bind {inp} to a stage that "
                                f"gives {want.__name__}")


def parse_override(text: str) -> tuple[str, str, Any]:
    """``"texture_flow.cfg_scale=2.0"`` -> ("texture_flow", "cfg_scale", 2.0); the value is parsed as YAML."""
    lhs, eq, rhs = text.partition("=")
    stage, dot, field = lhs.strip().partition(".")
    if not eq or not dot or not stage or not field:
        raise SpecError(f"--set {text}: expected stage.param=value (e.g. texture_flow.cfg_scale=2.0)")
    if not rhs.strip():
        return stage, field, ""
    try:
        value = load_limited(rhs, f"--set {lhs.strip()}")
    except SpecError as exc:
        if "not valid YAML" not in str(exc):
            raise  # over a limit: refused, never taken as a string
        value = rhs
    return stage, field, value


def _parse_stage(name: str, raw: Any, raw_stages: dict, reg: Registry, known_stages: list[str],
                 base_dir: Path) -> StageSpec:
    path = f"stages.{name}"
    if not isinstance(raw, dict):
        raise SpecError(f"{path}: expected a mapping with keys {', '.join(_STAGE_KEYS)}")
    for k in raw:
        if k not in _STAGE_KEYS:
            raise SpecError(f"{path}.{k}: unknown key{did_you_mean(k, _STAGE_KEYS)}; allowed: {', '.join(_STAGE_KEYS)}")
    impl = raw.get("implementation")
    if not isinstance(impl, str):
        choices = ", ".join(reg.implementations_of(name))
        raise SpecError(f"{path}.implementation: required (a registry name; for {name}: {choices})")
    if impl not in reg:
        raise SpecError(f"{path}.implementation: unknown implementation {impl!r}"
                        f"{did_you_mean(impl, reg.names())}; for {name}: {', '.join(reg.implementations_of(name))}")
    if reg.stage_of(impl) != name:
        raise SpecError(f"{path}.implementation: {impl!r} implements stage {reg.stage_of(impl)!r}, not {name!r}; "
                        f"for {name}: {', '.join(reg.implementations_of(name))}")
    decl = reg.get(impl)
    inputs = _parse_inputs(path, raw.get("inputs", []), raw_stages, decl)
    params = absolute_files(build_params(decl.params, raw.get("params"), f"{path}.params"), base_dir)
    return StageSpec(name, impl, inputs, params, decl)


def absolute_files(params: Any, base: Path) -> Any:
    """``params`` with relative ``file=True`` paths made absolute against ``base`` (YAML: its own directory)."""
    changes = {}
    for name in file_fields(type(params)):
        value = getattr(params, name)
        if value and not os.path.isabs(value):
            changes[name] = str((base / value).absolute())
    return dataclasses.replace(params, **changes) if changes else params


def _parse_inputs(path: str, raw: Any, raw_stages: dict, decl: StageDecl) -> dict[str, str]:
    sources = [s for s in raw_stages if s != IMAGE] + [IMAGE]
    if isinstance(raw, list):
        pairs = [(f"{path}.inputs[{i}]", s, s) for i, s in enumerate(raw)]
    elif isinstance(raw, dict):
        pairs = [(f"{path}.inputs.{k}", k, s) for k, s in raw.items()]
    else:
        raise SpecError(f"{path}.inputs: expected a list of stages (or image), got {type(raw).__name__}")
    inputs: dict[str, str] = {}
    for where, name, src in pairs:
        if not isinstance(src, str) or src not in sources:
            raise SpecError(f"{where}: unknown stage {src!r}{did_you_mean(src, sources)}; "
                            f"inputs are stages of this pipeline or 'image'")
        if src == path.split(".", 1)[1]:
            raise SpecError(f"{where}: stage cannot be its own input (cycle {src} → {src})")
        if name not in decl.inputs:
            raise SpecError(f"{where}: {name!r} is not an input of implementation {decl.implementation!r}"
                            f"{did_you_mean(name, decl.inputs)}; it takes: {', '.join(decl.inputs) or 'nothing'}")
        inputs[name] = src
    for name in decl.inputs:
        if name not in inputs:
            raise SpecError(f"{path}.inputs: missing input {name!r} required by implementation "
                            f"{decl.implementation!r} (takes: {', '.join(decl.inputs)})")
    return inputs


def _topological(stages: dict[str, StageSpec]) -> dict[str, StageSpec]:
    """Stages reordered inputs-first (stable w.r.t. YAML order); SpecError naming a cycle if there is one."""
    order: list[str] = []
    state: dict[str, int] = {}  # 1 = on the DFS stack, 2 = done

    def visit(name: str, trail: list[str]) -> None:
        if state.get(name) == 2:
            return
        if state.get(name) == 1:
            cycle = trail[trail.index(name):] + [name]
            raise SpecError(f"stages: cycle {' → '.join(cycle)}; remove one of these inputs")
        state[name] = 1
        for src in stages[name].inputs.values():
            if src != IMAGE:
                visit(src, trail + [name])
        state[name] = 2
        order.append(name)

    for name in stages:
        visit(name, [])
    return {n: stages[n] for n in order}
