"""Plan a run: every stage's key (computed up front — keys depend on upstream keys, never on values), whether
its cache entry is valid, which stages to compute and which cached values must actually be loaded.

A fully cached run loads nothing but the published outputs; a changed param loads only the direct inputs of
the stages that recompute (graphchain loaded every cached intermediate, see perf-facts §3).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from animallift.engine.errors import PipelineError, SpecError
from animallift.engine.keys import DigestCache, code_digest, file_digest, key_ingredients, key_of, tree_digest
from animallift.engine.params import file_fields, ignored_fields, params_to_data
from animallift.engine.spec import PipelineSpec
from animallift.engine.stage import IMAGE, ImageInput
from animallift.engine.store import Store


@dataclass
class StagePlan:
    """What a run will do with one stage.

    status: ``compute`` | ``cached`` | ``skip`` (outside the selection and not needed); reason: why it computes
    (``no cache entry``, ``forced``, ``corrupt entry: ...``); load: its cached value must be read (a computing
    consumer needs it, or it is a published output); publish: its directory artifact goes to OUT.
    """

    name: str
    key: str
    ingredients: dict
    code_files: dict
    status: str = "skip"
    reason: str = ""
    load: bool = False
    publish: bool = False


@dataclass
class ImagePlan:
    image: ImageInput
    stages: dict[str, StagePlan] = field(default_factory=dict)

    def selected(self) -> list[StagePlan]:
        return [p for p in self.stages.values() if p.status != "skip"]


@dataclass(frozen=True)
class Selection:
    """Stage selection flags of ``pipeline run``: only (set), from_, until, force (set)."""

    only: tuple[str, ...] = ()
    from_: str | None = None
    until: str | None = None
    force: tuple[str, ...] = ()

    def resolve(self, spec: PipelineSpec) -> set[str]:
        chosen = set(spec.stages)
        for s in self.only:
            spec.check_stage(s, "--only")
        for s in self.force:
            spec.check_stage(s, "--force")
        if self.only:
            chosen &= set(self.only)
        if self.from_:
            chosen &= {spec.check_stage(self.from_, "--from")} | spec.downstream(self.from_)
        if self.until:
            chosen &= {spec.check_stage(self.until, "--until")} | spec.upstream(self.until)
        if not chosen:
            raise SpecError("--only/--from/--until select no stage; check the flags against `pipeline graph`")
        return chosen


def image_input(path: str | Path, digests: DigestCache | None = None) -> ImageInput:
    p = Path(path)
    if not p.is_file():
        raise PipelineError(f"image '{p}' does not exist or is not a file; check the path")
    try:
        return ImageInput(str(p.absolute()), file_digest(p, digests))
    except OSError as exc:
        raise PipelineError(f"image '{p}' cannot be read ({exc.strerror}); check its permissions") from None


def stage_keys(spec: PipelineSpec, image: ImageInput,
               digests: DigestCache | None = None) -> dict[str, tuple[str, dict, dict]]:
    """Stage -> (key, ingredients, code files): the Merkle chain for one input image.

    A param declared ``param(..., ignored_if_set=OTHER)`` enters as null (a file param: as "") while the param
    OTHER is set: e.g. the model ``config`` is not read when a ``checkpoint`` is given, so editing it must not
    invalidate anything.
    """
    out: dict[str, tuple[str, dict, dict]] = {}
    for name, st in spec.stages.items():
        decl = st.decl
        code, code_files = code_digest(decl.code, roots=(decl.fn.__module__,), cache=digests)
        params = params_to_data(st.params)
        ignored = {f: other for f, other in ignored_fields(decl.params).items() if getattr(st.params, other)}
        files = {}
        for fname in file_fields(decl.params):
            value = params.pop(fname)
            if fname in ignored or not value:
                files[fname] = ""
                continue
            try:
                files[fname] = tree_digest(value, digests)
            except SpecError:
                raise SpecError(f"stages.{name}.params.{fname}: {value} does not exist; give an existing "
                                f"path (or \"\" for none)") from None
            except OSError as exc:
                raise SpecError(f"stages.{name}.params.{fname}: cannot read {value} ({exc.strerror})") from None
        for fname in ignored:
            if fname in params:
                params[fname] = None
        for label, path in (decl.files(st.params) if decl.files else {}).items():
            files[label] = tree_digest(path, digests)
        upstream = {inp: (f"image:{image.digest}" if src == IMAGE else out[src][0])
                    for inp, src in st.inputs.items()}
        ing = key_ingredients(stage=name, implementation=decl.implementation, version=decl.version, code=code,
                              params=params, upstream=upstream, files=files)
        out[name] = (key_of(ing), ing, code_files)
    return out


def plan_image(spec: PipelineSpec, image: ImageInput, store: Store, selection: Selection = Selection()) -> ImagePlan:
    """Decide compute / cached / skip per stage; raise PipelineError if a needed stage is outside the selection
    and has no cache entry."""
    chosen = selection.resolve(spec)
    plan = ImagePlan(image)
    for name, (key, ing, code_files) in stage_keys(spec, image, store.digests).items():
        sp = StagePlan(name, key, ing, code_files)
        entry, reason = store.check(name, key)
        if name in chosen:
            if name in selection.force:
                sp.status, sp.reason = "compute", "forced (--force)"
            elif entry is None:
                sp.status, sp.reason = "compute", reason
            else:
                sp.status = "cached"
        elif entry is not None:
            sp.status = "cached_outside"  # resolved below: needed -> cached, else skip
        sp.publish = name in chosen and name in spec.sinks() and spec.stages[name].decl.codec == "directory"
        plan.stages[name] = sp
    for name, sp in plan.stages.items():
        if sp.status != "compute":
            continue
        for src in spec.stages[name].inputs.values():
            if src == IMAGE:
                continue
            up = plan.stages[src]
            if up.status == "skip":
                raise PipelineError(f"stage {name} needs {src}, which has no cache entry and is outside the "
                                    f"selection; drop --only/--from or add --until {name}")
            if up.status in ("cached", "cached_outside"):
                up.status, up.load = "cached", True
    for sp in plan.stages.values():
        if sp.status == "cached_outside":
            sp.status = "skip"
        if sp.publish and sp.status == "cached":
            sp.load = True
    return plan
