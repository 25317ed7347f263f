"""The evaluation loop: every method on every sample of a split, the robustness protocol, and the summary rows.

Per-sample rows carry ``method``, ``condition`` ("clean", a corruption name, or "view_<b>" in the summary),
``sample``, ``species``, ``view`` (bucket 0/45/90) and the metrics. Summary rows are nan-aware means over
samples, one per (method, condition); ``n`` is the number of samples behind each.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm import tqdm

from animallift.evaluate import corruptions
from animallift.evaluate.data import EvalDataset, EvalSample
from animallift.evaluate.fur import l1_hair_cm, l2_hair_cm
from animallift.evaluate.geometry import ChamferConfig, chamfer_l1_protocol
from animallift.evaluate.predictors import Prediction
from animallift.evaluate.texture import texture_metrics

SUMMARY_KEYS = ("cd_l1", "l1_hair_cm", "l2_hair_cm", "tex_l1", "psnr", "ssim", "cat_agree", "cat_agree_coarse",
                "feat_cos", "niqe", "lpips", "mv_clip")
SHEET_VIEW = 1  # turntable view shown in the comparison sheet (azimuth 60°: side and front both visible)


@dataclass
class EvalOptions:
    """What to compute (the six-view metrics run when evaluate_dataset gets a ViewMetrics)."""

    limit: int | None = None
    chamfer: ChamferConfig = field(default_factory=ChamferConfig)
    robustness: bool = True
    sheet_samples: int = 6
    seed: int = 0


@dataclass
class EvalResult:
    samples: list[dict] = field(default_factory=list)
    summary: list[dict] = field(default_factory=list)
    unavailable: dict[str, str] = field(default_factory=dict)
    sheet: list[list[np.ndarray]] = field(default_factory=list)
    sheet_header: list[str] = field(default_factory=list)
    sheet_labels: list[str] = field(default_factory=list)
    """One label per sheet row: the sample id or photo name with its species and breed."""


def reference_metrics(pred: Prediction, s: EvalSample, faces: np.ndarray, uv_mask: np.ndarray,
                      chamfer: ChamferConfig) -> dict[str, float]:
    """cd_l1, l1_hair_cm, l2_hair_cm, tex_l1, psnr, ssim of one prediction against its GT sample."""
    out = {"cd_l1": chamfer_l1_protocol(pred.vertices, s.vertices, faces, chamfer),
           "l1_hair_cm": l1_hair_cm(pred.fur_offsets, s.fur_offsets, s.fur_mask),
           "l2_hair_cm": l2_hair_cm(pred.fur_offsets, s.fur_offsets, s.fur_mask)}
    out.update(texture_metrics(pred.texture, s.texture, uv_mask))
    return out


class ViewMetrics:
    """Six-view metrics with caches: a baseline that returns the same Prediction object is rendered once."""

    def __init__(self, renderer, scorer, optional=None):
        from animallift.evaluate.niqe import niqe

        self.renderer, self.scorer, self.optional, self._niqe = renderer, scorer, optional, niqe
        self._cache: dict[int, tuple] = {}

    def views(self, pred: Prediction) -> tuple[list[np.ndarray], object, float]:
        key = id(pred)
        if key not in self._cache or self._cache[key][0] is not pred:
            views = self.renderer.render(pred)
            sem = self.scorer.analyse(views)
            nq = float(np.mean([self._niqe(v) for v in views]))
            self._cache[key] = (pred, views, sem, nq)
        _, views, sem, nq = self._cache[key]
        return views, sem, nq

    def metrics(self, image: np.ndarray, pred: Prediction, input_sem=None,
                tag: str = "model") -> tuple[dict, list[np.ndarray]]:
        from animallift.evaluate.semantic import consistency

        views, sem, nq = self.views(pred)
        inp = input_sem if input_sem is not None else self.scorer.analyse([image])
        out = dict(consistency(inp, sem))
        out["niqe"] = nq
        if self.optional is not None:
            out.update(self.optional.per_sample(image, views, tag))
        return out, views

    def forget(self, pred: Prediction) -> None:
        self._cache.pop(id(pred), None)


def _mean(values: Sequence[float]) -> float:
    arr = np.asarray([v for v in values if isinstance(v, int | float)], dtype=np.float64)
    arr = arr[np.isfinite(arr)]
    return float(arr.mean()) if arr.size else float("nan")


def summarise(rows: list[dict], group: Callable[[dict], tuple[str, str] | None]) -> list[dict]:
    """Mean of SUMMARY_KEYS per group key (method, condition); rows mapped to None are skipped."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        g = group(r)
        if g is not None:
            groups.setdefault(g, []).append(r)
    out = []
    for (method, cond), rs in groups.items():
        row = {"method": method, "condition": cond, "n": len(rs)}
        for k in SUMMARY_KEYS:
            if any(k in r for r in rs):
                row[k] = _mean([r.get(k, math.nan) for r in rs])
        out.append(row)
    return out


def evaluate_dataset(ds: EvalDataset, split: str, predictors: Sequence, template, opts: EvalOptions,
                     view_metrics: ViewMetrics | None = None, progress: bool = True) -> EvalResult:
    """Run every predictor on every sample of ``split``; see module docstring for the rows produced.

    template: provides faces [F,3] and uv_mask(res). view_metrics: None skips the six-view metrics.
    """
    res = EvalResult()
    ids = ds.sample_ids(split)[: opts.limit] if opts.limit else ds.sample_ids(split)
    uv_masks: dict[int, np.ndarray] = {}
    model = next((p for p in predictors if p.name == "model"), None)
    for sid in tqdm(ids, desc=f"eval {split}", unit="sample", disable=not progress):
        s = ds.load(sid)
        ht = s.texture.shape[0]
        if ht not in uv_masks:
            uv_masks[ht] = np.asarray(template.uv_mask(ht), dtype=bool)
        try:
            view = corruptions.view_bucket(corruptions.camera_azimuth_deg(s.meta))
        except Exception:  # noqa: BLE001 - a missing camera only loses the viewpoint breakdown
            view = None
        base = {"sample": sid, "species": s.species, "breed": s.breed, "view": view}
        input_sem = view_metrics.scorer.analyse([s.image]) if view_metrics else None
        sheet_row = [s.image] if len(res.sheet) < opts.sheet_samples else None
        if view_metrics is not None:
            gt = Prediction(s.vertices, s.texture.astype(np.float32) / 255.0, s.fur_offsets, s.fur_density)
            m, views = view_metrics.metrics(s.image, gt, input_sem, "gt_asset")
            res.samples.append({**base, "method": "gt_asset", "condition": "clean", **m})
            view_metrics.forget(gt)
            if sheet_row is not None:
                sheet_row.append(views[SHEET_VIEW])
        elif sheet_row is not None:
            sheet_row.append(s.texture)
        for p in predictors:
            pred = p.predict(s.image, s)
            row = {**base, "method": p.name, "condition": "clean",
                   **reference_metrics(pred, s, template.faces, uv_masks[ht], opts.chamfer)}
            if view_metrics is not None:
                m, views = view_metrics.metrics(s.image, pred, input_sem, p.name)
                row.update(m)
                if p is model:
                    view_metrics.forget(pred)
                if sheet_row is not None:
                    sheet_row.append(views[SHEET_VIEW])
            elif sheet_row is not None:
                sheet_row.append(np.clip(np.rint(pred.texture * 255), 0, 255).astype(np.uint8))
            res.samples.append(row)
        if model is not None and opts.robustness:
            seed = int(s.meta.get("seed", 0)) + opts.seed
            for name in corruptions.CORRUPTIONS:
                img = corruptions.corrupt(s.image, name, seed=seed)
                pred = model.predict(img, s)
                res.samples.append({**base, "method": "model", "condition": name,
                                    **reference_metrics(pred, s, template.faces, uv_masks[ht], opts.chamfer)})
        if sheet_row is not None:
            res.sheet.append(sheet_row)
            res.sheet_labels.append(f"{sid}  {s.species} / {s.breed}")
    res.sheet_header = ["input", "GT"] + [p.name for p in predictors]
    res.summary = summarise(res.samples, lambda r: (r["method"], r["condition"]))
    res.summary += summarise(
        res.samples, lambda r: (r["method"], f"view_{r['view']}")
        if r["method"] == "model" and r["condition"] == "clean" and r["view"] is not None else None)
    if view_metrics is not None and view_metrics.optional is not None:
        _add_set_level(res, view_metrics.optional)
    return res


def _add_set_level(res: EvalResult, optional) -> None:
    """Set-level Fréchet metrics (inputs vs. renders of each method) go on each method's clean row."""
    for row in res.summary:
        if row["condition"] == "clean":
            row.update(optional.set_level(row["method"]))


def _photo_label(name: str, recognize) -> str:
    """A photo's sheet label: its file name and, when the pipeline recognised it (``recognize``: its
    Recognition), the species and top breed."""
    if recognize is None:
        return name
    info = recognize.summary()
    breed = info["breeds"][0]["breed"] if info.get("breeds") else "?"
    return f"{name}  {info['species']} / {breed} ({info['confidence']:.2f})"


def evaluate_photos(paths: Sequence[Path], predictor, view_metrics: ViewMetrics, progress: bool = True) -> EvalResult:
    """Reference-free metrics (semantic, NIQE, optional) of the model on real photos: a row per photo + mean."""
    from animallift.imaging import load_image
    from animallift.preprocess import crop_square

    res = EvalResult()
    for path in tqdm(paths, desc="eval photos", unit="photo", disable=not progress):
        loaded = load_image(path)
        img = np.clip(np.rint(loaded.rgb * 255.0), 0, 255).astype(np.uint8)
        pred = predictor.predict(img, None)  # the pipeline's stages: they find and crop the animal themselves
        encoded = getattr(predictor, "last", {}).get("encode")
        if encoded is not None:  # the crop the model saw
            crop = np.asarray(encoded["image"]).transpose(1, 2, 0)
        else:  # a baseline sees nothing: show the photo's centre square
            h, w = img.shape[:2]
            s = max(h, w)
            crop = crop_square(loaded.rgb, ((w - s) // 2, (h - s) // 2, (w - s) // 2 + s, (h - s) // 2 + s),
                               256).transpose(1, 2, 0)
        crop = np.clip(np.rint(crop * 255.0), 0, 255).astype(np.uint8)
        m, views = view_metrics.metrics(img, pred, tag=predictor.name)
        view_metrics.forget(pred)
        res.samples.append({"method": predictor.name, "condition": "photo", "sample": Path(path).name, **m})
        res.sheet.append([img, crop] + [views[i] for i in (0, 1, 3)])
        res.sheet_labels.append(_photo_label(Path(path).name, getattr(predictor, "last", {}).get("recognize")))
    res.sheet_header = ["photo", "model input", "view 0°", "view 60°", "view 180°"]
    mean = summarise(res.samples, lambda r: (r["method"], "mean"))
    if view_metrics.optional is not None:
        mean[0].update(view_metrics.optional.set_level(predictor.name))
    res.summary = [{"n": 1, **r} for r in res.samples] + mean
    return res
