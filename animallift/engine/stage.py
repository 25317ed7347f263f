"""Stage declarations and the registry that maps implementation names to them.

A stage implementation is declared once, next to its thin function::

    @dataclass(frozen=True)
    class FlowParams:
        steps: int = param(50, "sampler steps")
        cfg_scale: float = param(3.0, "classifier-free guidance scale")

    def sample(p: FlowParams, *, encode): ...

    DECLARATION = declare(stage="texture_flow", implementation="model_texture_flow", version="1",
                          inputs=("encode",), params=FlowParams, codec="safetensors", fn=sample)

The function receives its params instance and its inputs as keyword arguments (loaded, typed values: never
paths), plus ``ctx`` (a :class:`StageContext`) when it takes a parameter of that name; it returns the value
that the declared codec stores. The code digest covers the module of ``fn`` and everything it imports from
``animallift.*``, transitively (:func:`animallift.engine.keys.code_digest`); ``code=`` adds modules the
imports do not show. The registry loads stage modules lazily from their dotted path, so the engine
itself never imports torch or domain code.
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
    keyword arguments; params: frozen params dataclass; codec: name in :mod:`animallift.engine.codecs`;
    code: extra dotted modules/packages for the code digest (the module of ``fn`` and its transitive
    ``animallift.*`` imports always count); deterministic: same key -> same
    bytes (recorded in the manifest); files: extra key files, see :func:`declare`.
    """

    stage: str
    implementation: str
    version: str
    inputs: tuple[str, ...]
    params: type
    codec: str
    code: tuple[str, ...]
    fn: Callable[..., Any]
    deterministic: bool = True
    wants_ctx: bool = False
    files: Callable[[Any], dict[str, str]] | None = None
    outputs: Any = None
    """the declared outputs (:mod:`animallift.engine.contract`), checked on every call; None: undeclared"""

    def __call__(self, params: Any, inputs: dict[str, Any], ctx: StageContext) -> Any:
        from animallift.engine.contract import check_outputs

        kwargs = dict(inputs)
        if self.wants_ctx:
            kwargs["ctx"] = ctx
        value = self.fn(params, **kwargs)
        check_outputs(self.implementation, self.outputs, value)
        return value


def declare(*, stage: str, implementation: str, version: str, inputs: tuple[str, ...], params: type,
            codec: str, fn: Callable[..., Any], code: tuple[str, ...] = (), deterministic: bool = True,
            files: Callable[[Any], dict[str, str]] | None = None, outputs: Any = None) -> StageDecl:
    """Check and build a :class:`StageDecl` (raises DeclarationError on any inconsistency).

    ``files(params) -> {label: path}`` names extra files whose bytes enter the key (e.g. pretrained weights
    shipped in a package); params declared with ``param(..., file=True)`` are covered without it.
    ``outputs``: the artifact's contract (:mod:`animallift.engine.contract`): ``{name: out(dtype, *shape)}``
    for a dict of arrays, one ``out(...)`` for an image; checked whenever the stage runs.
    """
    from animallift.engine.contract import Out
    from animallift.engine.codecs import CODECS

    for label, name in (("stage", stage), ("implementation", implementation)):
        if not _NAME.match(name):
            raise DeclarationError(f"{label} name {name!r} must match [a-z][a-z0-9_]*")
    if codec not in CODECS:
        raise DeclarationError(f"{implementation}: unknown codec {codec!r}{did_you_mean(codec, CODECS)}")
    check_params_class(params)
    sig = inspect.signature(fn)
    names = list(sig.parameters)
    if not names:
        raise DeclarationError(f"{implementation}: fn must take the params instance first")
    kw = set(names[1:])
    wants_ctx = "ctx" in kw
    if kw - {"ctx"} != set(inputs):
        raise DeclarationError(f"{implementation}: fn keyword arguments {sorted(kw - {'ctx'})} "
                               f"must equal declared inputs {sorted(inputs)}")
    if outputs is not None:
        dict_codec = codec in ("npz", "safetensors")
        if dict_codec and not (isinstance(outputs, dict) and all(isinstance(v, Out) for v in outputs.values())):
            raise DeclarationError(f"{implementation}: outputs of a {codec} stage are {{name: out(...)}}")
        if not dict_codec and not isinstance(outputs, Out):
            raise DeclarationError(f"{implementation}: outputs of a {codec} stage are one out(...)")
    return StageDecl(stage, implementation, str(version), tuple(inputs), params, codec, tuple(code), fn,
                     deterministic, wants_ctx, files, outputs)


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
