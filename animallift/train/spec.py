"""What a model expects to be fed: the resolutions a dataset reader brings every sample to."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TargetSpec:
    """Resolutions of one training sample as the model sees it.

    ``None`` in a field keeps the stored resolution (useful to inspect a dataset as it is on disk).
    """

    image_res: int | None = None
    """Input photo side R (pixels)."""
    texture_res: int | None = None
    """UV texture side Ht = Wt (texels)."""
    fur_res: int | None = None
    """Fur grid side Hf = Wf (UV cells)."""
    strand_points: int | None = None
    """Points per guide strand S, root included (S − 1 offsets are stored)."""

    @classmethod
    def from_model_config(cls, cfg) -> "TargetSpec":
        """From an ``animallift.model`` ModelConfig: image_size, autoencoder.resolution, fur.grid/strand_points."""
        return cls(image_res=int(cfg.image_size), texture_res=int(cfg.autoencoder.resolution),
                   fur_res=int(cfg.fur.grid), strand_points=int(cfg.fur.strand_points))
