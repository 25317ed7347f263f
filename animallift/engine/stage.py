"""Stage declarations and the registry that maps implementation names to them.

A stage implementation is declared once, next to its thin function; its signature is the declaration::

    def sample(p: FlowParams, *, encode: Encoding, recognize: Recognition) -> TextureLatent: ...

    DECLARATION = declare(stage="texture_flow", implementation="model_texture_flow", version="1", fn=sample)

- the first parameter's annotation is the params class: a frozen dataclass of :func:`animallift.fields.param`
  fields (the domain's config dataclass itself, where the stage is a thin call into domain code);
- the keyword-only parameters name the inputs (``image`` is the photo, an :class:`ImageInput`; ``ctx`` a
  :class:`StageContext`); each receives the loaded, typed output of the stage bound to it, never a path;
- the return annotation is the output type: a frozen dataclass whose :func:`animallift.fields.array` fields are
  the artifact's contract and codec (:mod:`animallift.engine.contract`, :mod:`animallift.engine.codecs`), or
  :class:`animallift.engine.codecs.DirectoryArtifact` for a folder of files.

The code digest covers the module of ``fn`` and everything it imports from ``animallift.*``, transitively
(:func:`animallift.engine.keys.code_digest`); ``code=`` adds modules the imports do not show. The registry
loads stage modules lazily from their dotted path, so the engine itself never imports torch or domain code.
"""
from __future__ import annotations

import dataclasses
import importlib
import inspect
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from animallift.engine.errors import DeclarationError, SpecError, did_you_mean
from animallift.engine.params import check_params_class

IMAGE = "image"
"""The pseudo-stage naming the input photo; a stage that lists it receives an :class:`ImageInput`."""

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


@dataclass(frozen=True)
class ImageInput:
    """The input photo as the engine knows it: its path and the sha256 of its bytes (the key ingredient)."""

    path: str
    digest: str


@dataclass
class StageContext:
    """Per-run services for a stage function: a scratch directory on the cache's filesystem, and its key."""

    stage: str
    key: str
    scratch: Path
    """Empty directory the stage may write files into (e.g. the USD asset of a ``directory`` artifact)."""


@dataclass(frozen=True)
class StageDecl:
    """One implementation of one DAG node.

    stage: DAG node name it implements (``texture_flow``); implementation: registry name; version: bumped by
    hand when behaviour changes in a way the code digest cannot see; inputs: input names, passed to ``fn`` as
    keyword arguments (with their annotated types in ``input_types``); params: frozen params dataclass;
    output: the output type (a frozen dataclass of arrays, or DirectoryArtifact); codec: its codec's name in
    :mod:`animallift.engine.codecs`; code: extra dotted modules/packages for the code digest (the module of
    ``fn`` and its transitive ``animallift.*`` imports always count); deterministic: same key -> same bytes
    (recorded in the manifest); files: extra key files, see :func:`declare`.
    """

    stage: str
    implementation: str
    version: str
    inputs: tuple[str, ...]
    params: type
    codec: str
    code: tuple[str, ...]
    fn: Callable[..., Any]
    output: type
    input_types: tuple[Any, ...] = ()
    deterministic: bool = True
    wants_ctx: bool = False
    files: Callable[[Any], dict[str, str]] | None = None

    def __call__(self, params: Any, inputs: dict[str, Any], ctx: StageContext) -> Any:
        """Run the stage and check its output; returns the output as a downstream stage receives it (the
        codec's :func:`~animallift.engine.codecs.normalize`d form, the same computed or loaded)."""
        from animallift.engine.codecs import normalize
        from animallift.engine.contract import check_outputs

        kwargs = dict(inputs)
        if self.wants_ctx:
            kwargs["ctx"] = ctx
        value = self.fn(params, **kwargs)
        check_outputs(self.implementation, self.output, value)
        return value if self.codec == "directory" else normalize(value)


def declare(*, stage: str, implementation: str, version: str, fn: Callable[..., Any], code: tuple[str, ...] = (),
            deterministic: bool = True, files: Callable[[Any], dict[str, str]] | None = None) -> StageDecl:
    """Check and build a :class:`StageDecl` from ``fn``'s signature (raises DeclarationError on any
    inconsistency): params class, inputs and output type as the module docstring says.

    ``files(params) -> {label: path}`` names extra files whose bytes enter the key (e.g. pretrained weights
    shipped in a package); params declared with ``param(..., file=True)`` are covered without it.
    """
    import typing

    from animallift.engine.codecs import DirectoryArtifact
    from animallift.engine.contract import check_output_type

    for label, name in (("stage", stage), ("implementation", implementation)):
        if not _NAME.match(name):
            raise DeclarationError(f"{label} name {name!r} must match [a-z][a-z0-9_]*")
    try:
        hints = typing.get_type_hints(fn)
    except NameError as exc:
        raise DeclarationError(f"{implementation}: an annotation of fn names an unknown type ({exc}); import it "
                               "at module level") from None
    sig = inspect.signature(fn)
    params_list = list(sig.parameters.values())
    if not params_list or params_list[0].kind not in (inspect.Parameter.POSITIONAL_ONLY,
                                                      inspect.Parameter.POSITIONAL_OR_KEYWORD):
        raise DeclarationError(f"{implementation}: fn must take the params instance first")
    params = hints.get(params_list[0].name)
    if params is None:
        raise DeclarationError(f"{implementation}: annotate fn's first parameter with its params class")
    check_params_class(params)
    rest = params_list[1:]
    if any(p.kind is not inspect.Parameter.KEYWORD_ONLY for p in rest):
        raise DeclarationError(f"{implementation}: inputs are keyword-only parameters (after `*`)")
    wants_ctx = any(p.name == "ctx" for p in rest)
    inputs = tuple(p.name for p in rest if p.name != "ctx")
    if "return" not in hints:
        raise DeclarationError(f"{implementation}: annotate fn's return type (a frozen dataclass of arrays)")
    output = hints["return"]
    check_output_type(implementation, output)
    codec = "directory" if output is DirectoryArtifact else "arrays"
    return StageDecl(stage, implementation, str(version), inputs, params, codec, tuple(code), fn, output,
                     tuple(hints.get(n) for n in inputs), deterministic, wants_ctx, files)


class Registry:
    """Implementation name -> declaration; entries are either declarations or lazy ``(stage, module)`` pairs."""

    def __init__(self):
        self._decls: dict[str, StageDecl] = {}
        self._lazy: dict[str, tuple[str, str]] = {}

    def add(self, decl: StageDecl) -> StageDecl:
        self._decls[decl.implementation] = decl
        return decl

    def add_lazy(self, implementation: str, stage: str, module: str) -> None:
        """Register ``implementation`` of ``stage`` as living in ``module`` (imported on first :meth:`get`)."""
        self._lazy[implementation] = (stage, module)

    def names(self) -> list[str]:
        return sorted(set(self._decls) | set(self._lazy))

    def stage_of(self, implementation: str) -> str:
        if implementation in self._decls:
            return self._decls[implementation].stage
        return self._lazy[implementation][0]

    def stages(self) -> list[str]:
        return sorted({self.stage_of(n) for n in self.names()})

    def implementations_of(self, stage: str) -> list[str]:
        return [n for n in self.names() if self.stage_of(n) == stage]

    def __contains__(self, implementation: str) -> bool:
        return implementation in self._decls or implementation in self._lazy

    def get(self, implementation: str) -> StageDecl:
        """The declaration, importing its module on first use; SpecError for an unknown name."""
        if implementation in self._decls:
            return self._decls[implementation]
        if implementation not in self._lazy:
            raise SpecError(f"unknown implementation {implementation!r}{did_you_mean(implementation, self.names())}")
        stage, modname = self._lazy[implementation]
        module = importlib.import_module(modname)
        found = [v for v in vars(module).values() if isinstance(v, StageDecl) and v.implementation == implementation]
        if len(found) != 1:
            raise DeclarationError(f"module {modname} must declare exactly one StageDecl named {implementation!r}")
        if found[0].stage != stage:
            raise DeclarationError(f"{implementation} is registered for stage {stage!r} but declares {found[0].stage!r}")
        return self.add(found[0])


def default_registry() -> Registry:
    """The real stages: ``animallift.stages.IMPLEMENTATIONS`` (implementation -> (stage, module)); nothing imported."""
    table = importlib.import_module("animallift.stages").IMPLEMENTATIONS
    reg = Registry()
    for impl, (stage, module) in table.items():
        reg.add_lazy(impl, stage, module)
    return reg


def params_fields(decl: StageDecl) -> list[str]:
    return [f.name for f in dataclasses.fields(decl.params)]
