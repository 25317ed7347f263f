"""Errors raised by the pipeline engine: ``PipelineError`` and its subclasses, all one-line user messages."""
from __future__ import annotations

from animallift.errors import AnimalLiftError
from animallift.typed_data import did_you_mean  # noqa: F401 - re-exported: the engine's messages use it


class PipelineError(AnimalLiftError):
    """Base of every failure of the pipeline engine (spec, cache, execution)."""


class SpecError(PipelineError):
    """pipeline.yaml, a ``--set`` override or a stage selection flag is invalid; the message names the YAML path."""


class DeclarationError(PipelineError):
    """A stage implementation is declared inconsistently (programming error in ``stages/*.py``)."""


class StageOutputError(PipelineError):
    """A stage returned a value that breaks its declared outputs (names, dtypes, shapes): a bug in the stage."""


class CorruptEntryError(PipelineError):
    """A cache entry failed verification (missing manifest or payload, digest mismatch); it will be recomputed."""

    def __init__(self, stage: str, key: str, reason: str):
        super().__init__(f"cache entry {stage}/{key[:12]} is corrupt: {reason}")
        self.stage, self.key, self.reason = stage, key, reason

    def __reduce__(self):  # keep picklable for dask.distributed transport
        return (CorruptEntryError, (self.stage, self.key, self.reason))
