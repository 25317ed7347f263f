"""The model as ``pipeline run`` executes it: the stage functions of a pipeline file, called in-process.

Evaluation predicts through exactly the code a user's run executes (recognize → encode → geometry, fur, texture
and whatever a pipeline file swaps in), so MODEL.md's numbers are the numbers of ``pipeline run``. Only the
cache and the USD export are left out: the stages' typed outputs go from one function to the next in memory (the
same values their codecs would store and load). Each image is written to a temporary PNG, because stages read the photo from
a file, as in a run.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from animallift.evaluate.data import EvalSample
from animallift.evaluate.predictors import Prediction, to_gt_resolution

OUTPUTS = ("geometry", "fur", "texture")
"""The stages whose values make a prediction: usd_export's vertices, fur maps and texture inputs."""


class PipelinePredictor:
    """predict(image uint8 [H,W,3], sample) -> Prediction through the stage functions of ``pipeline``."""

    name = "model"

    def __init__(self, pipeline: str | Path | None = None, overrides: tuple[str, ...] = (),
                 texture_source: str | None = None, outputs: tuple[str, ...] | None = None):
        from animallift.engine.spec import load_spec

        self.spec = load_spec(pipeline, overrides=tuple(overrides))
        usd = self.spec.stages.get("usd_export")
        # the stage that feeds usd_export's texture input is the texture a user gets
        self.texture_stage = texture_source or (usd.inputs.get("texture", "texture") if usd else "texture")
        # ``outputs``: run only these stages and what they need (e.g. the prior-first head's training
        # features need recognize and encode alone)
        self.needed = self._ancestors(outputs or ("geometry", "fur", self.texture_stage))
        self.last: dict = {}
        """the stage values of the latest prediction (e.g. encode's ``image``: the crop the model saw)."""

    def _ancestors(self, names) -> set[str]:
        todo, seen = [n for n in names if n in self.spec.stages], set()
        while todo:
            n = todo.pop()
            if n in seen:
                continue
            seen.add(n)
            todo += [s for s in self.spec.stages[n].inputs.values() if s != "image"]
        return seen

    def run_stages(self, image_path: str | Path) -> dict:
        """{stage: value} of every needed stage on the photo file (values as the stage functions return them)."""
        from animallift.engine.stage import ImageInput, StageContext
        from animallift.imaging import file_digest

        img = ImageInput(str(image_path), file_digest(image_path))
        values: dict = {}
        with tempfile.TemporaryDirectory(prefix="animallift-eval-") as tmp:
            for name, st in self.spec.stages.items():
                if name not in self.needed:
                    continue
                inputs = {k: img if src == "image" else values[src] for k, src in st.inputs.items()}
                ctx = StageContext(stage=name, key="eval", scratch=Path(tmp) / name)
                ctx.scratch.mkdir()
                values[name] = st.decl(st.params, inputs, ctx)
        return values

    def predict_raw(self, image: np.ndarray):
        """(vertices [N,3], texture float [Ht,Wt,3] in [0,1], offsets [Hf,Wf,S-1,3], density [Hf,Wf])."""
        from animallift.imaging import write_png

        with tempfile.TemporaryDirectory(prefix="animallift-eval-img-") as tmp:
            path = Path(tmp) / "photo.png"
            write_png(path, np.ascontiguousarray(image))
            values = self.run_stages(path)
        self.last = values
        tex = np.asarray(values[self.texture_stage].rgb, np.float32) / 255.0
        return (np.asarray(values["geometry"].vertices, np.float32), tex,
                np.asarray(values["fur"].offsets, np.float32), np.asarray(values["fur"].density, np.float32))

    def predict(self, image: np.ndarray, sample: EvalSample | None) -> Prediction:
        verts, tex, off, den = self.predict_raw(image)
        if sample is not None:
            tex, off, den = to_gt_resolution(tex, off, den, sample)
        return Prediction(verts, tex, off, den)
