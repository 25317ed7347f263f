"""Six uniform turntable renders of a predicted (or GT) asset, for the reference-free appearance metrics.

Mesh in the canonical zero pose with its UV texture, plus the guide strands rebuilt from the fur map
(``animallift.fur.strand_rebuild``), each strand coloured by the texture at its root. Uses the dataset
renderer's ``render_turntable`` (azimuths 0, 60, …, 300°, fixed lighting, neutral backdrop, deterministic).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.evaluate.predictors import Prediction


@dataclass(frozen=True)
class RenderSettings:
    """res: output size in px (NIQE needs > 193). ssaa: supersampling. fur: draw guide strands."""

    res: int = 256
    ssaa: int = 2
    fur: bool = True


def _texture_at(texture: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Nearest texel colour at uv [M,2] (contracts UV convention) from float [H,W,3] -> [M,3]."""
    h, w = texture.shape[:2]
    c = np.clip((uv[:, 0] * w).astype(np.int64), 0, w - 1)
    r = np.clip(((1.0 - uv[:, 1]) * h).astype(np.int64), 0, h - 1)
    return texture[r, c]


class AssetRenderer:
    """Holds the template's topology and UV-cell lookups; renders Predictions to 6 uint8 views."""

    def __init__(self, template, settings: RenderSettings = RenderSettings()):
        self.t = template
        self.settings = settings
        self._lookups: dict[int, tuple] = {}

    def _lookup(self, res: int):
        if res not in self._lookups:
            self._lookups[res] = self.t.uv_cell_lookup(res)
        return self._lookups[res]

    def strands(self, pred: Prediction):
        from animallift.fur.strand_rebuild import rebuild_strands
        from animallift.synth.render.scene import Strands

        hf = pred.fur_offsets.shape[0]
        g = rebuild_strands(self._lookup(hf), pred.vertices, self.t.faces, pred.fur_offsets, pred.fur_density,
                            None, uv=self.t.uv, uv_faces=self.t.uv_faces)
        # zero-length strands (bald cells) add nothing but cost
        keep = np.linalg.norm(g.points[:, -1] - g.points[:, 0], axis=1) > 1e-5
        if not keep.any():
            return None
        colors = _texture_at(np.clip(pred.texture, 0, 1), g.root_uv[keep])
        return Strands(points=g.points[keep], colors=colors, widths=g.widths[keep])

    def render(self, pred: Prediction) -> list[np.ndarray]:
        """Prediction -> 6 RGB uint8 [res,res,3] views."""
        from animallift.synth.render.render import render_turntable

        s = self.settings
        strands = self.strands(pred) if s.fur else None
        views = render_turntable(pred.vertices, self.t.faces, self.t.uv, self.t.uv_faces,
                                 np.clip(pred.texture, 0, 1).astype(np.float32), strands, res=s.res, ssaa=s.ssaa)
        return [np.clip(np.rint(v * 255.0), 0, 255).astype(np.uint8) for v in views]
