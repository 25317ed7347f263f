"""``pipeline train-prior``: train the prior-first geometry head (model/prior_geometry.py) on renders.

Features come from exactly what ``pipeline run`` computes: each render goes through the pipeline file's
``recognize`` and ``encode`` stage functions (evaluate/pipeline_predictor.py), and the head's inputs are built by
the geometry stage's own :func:`animallift.recognize.shape_prior.prior_inputs`. So the head learns the
recognizer's real behaviour on renders (often unsure, sometimes wrong) and the pipeline's crop, not the renders'
own framing. Targets are the render's shape coefficients, fitted from its ground-truth mesh (exact for meshes of
the shape space; keys the data never varies are not learned: the head passes them through).

Prior replacement (issue 10: "train with the ground-truth breed's prior, perturbed, and sometimes replaced by a
wrong one"): in a share of training rows the recognizer's reading is replaced by a sure reading of the right
species whose breed coefficients are the ground truth plus noise, and in a smaller share by a sure reading of a
wrong animal. Real photos give sure, mostly right readings, which our renders rarely do (MODEL.md); without
these rows the head would learn to distrust every sure prior.

RUN/ after a run:
    features/<dataset>-<split>.safetensors   cached inputs + targets (resumable; rebuilt when the pipeline changes)
    losses.jsonl, losses.csv, loss_curve.png
    final/model.safetensors, final/config.json   the head at its lowest validation loss (selected on val)
    summary.json
"""
from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from animallift.canon.morphology import SPECIES
from animallift.errors import InputError
from animallift.folders import claim_folder
from animallift.recognize.shape_prior import PRIOR_INPUTS

FEATURE_VERSION = "1"


@dataclass
class PriorTrainOptions:
    data: list[Path]
    out: Path
    pipeline: Path | None = None
    """pipeline file whose recognize/encode/geometry stages make the features (None: the default)"""
    train_limit: int | None = None
    val_limit: int | None = None
    steps: int = 3000
    batch_size: int = 64
    lr: float = 1e-3
    weight_decay: float = 0.05
    hidden: int = 256
    dropout: float = 0.1
    feature_dropout: float = 0.2
    use_feature: bool = True
    use_head: bool = True
    """read the v1 head's species and shape (False with use_feature False: the recognizer's reading alone)"""
    gt_prior_share: float = 0.3
    """training rows whose reading is replaced by a sure one of the right animal (GT coefficients + noise)"""
    wrong_prior_share: float = 0.1
    """training rows whose reading is replaced by a sure one of a wrong animal"""
    prior_noise: float = 0.5
    """noise of a replaced prior, in units of the training spread of each coefficient"""
    val_every: int = 100
    seed: int = 0
    progress: bool = True


# ---------------------------------------------------------------- features


def _pipeline_digest(pipeline: Path | None) -> str:
    """What the features depend on: the three stages' params, their code (with its imports, as a stage cache key
    counts it; shape_prior owns prior_inputs) and the network's weights."""
    from animallift.engine.keys import code_digest, sha256_bytes
    from animallift.engine.spec import load_spec
    from animallift.stages._model import model_id

    spec = load_spec(pipeline)
    names = [n for n in ("recognize", "encode", "geometry") if n in spec.stages]
    parts = {n: repr(spec.stages[n].params) for n in names}
    parts["code"] = code_digest(("animallift.recognize.shape_prior",),
                                tuple(spec.stages[n].decl.fn.__module__ for n in names))[0]
    parts["model"] = model_id(spec.stages["geometry"].params).tobytes().hex()
    return sha256_bytes(json.dumps(parts, sort_keys=True).encode())[:16]


def feature_file(out: Path, data: Path, split: str) -> Path:
    return out / "features" / f"{data.resolve().name}-{split}.safetensors"


def extract_features(data: Path, split: str, path: Path, pipeline: Path | None = None, limit: int | None = None,
                     progress: bool = True, save_every: int = 50) -> dict[str, np.ndarray]:
    """{name: [n, ·] float32} of PRIOR_INPUTS plus "target" (GT coefficients) and "species" (index) for the
    first ``limit`` samples of ``split``; resumable: rows already in ``path`` (same pipeline) are kept."""
    import tempfile

    from safetensors.numpy import load_file, save_file

    from animallift.imaging import write_png

    from animallift.evaluate.data import EvalDataset
    from animallift.evaluate.pipeline_predictor import PipelinePredictor
    from animallift.recognize.shape_prior import coefficient_fit, prior_inputs
    from animallift.stages._model import encoder_output, load_model
    from animallift.train.dataset import check_template_digest

    ds = EvalDataset(data)
    check_template_digest(ds.template_digest, where=str(data))
    ids = ds.sample_ids(split)[:limit] if limit else ds.sample_ids(split)
    if not ids:
        raise InputError(f"{data} has no {split} samples; build them with `pipeline datagen --only {split}`")
    digest = f"{FEATURE_VERSION}-{_pipeline_digest(pipeline)}"
    rows: dict[str, dict[str, np.ndarray]] = {}
    if path.is_file():
        from safetensors import safe_open

        with safe_open(str(path), "np") as fh:
            meta = fh.metadata() or {}
        if meta.get("digest") == digest:
            arrays = load_file(str(path))
            for i, sid in enumerate(json.loads(meta["ids"])):
                rows[sid] = {k: v[i:i + 1] for k, v in arrays.items()}
    predictor = PipelinePredictor(pipeline, outputs=("recognize", "encode"))
    geo = predictor.spec.stages["geometry"].params
    model, template = load_model(geo)
    fit = coefficient_fit(template)
    todo = [sid for sid in ids if sid not in rows]
    t0 = time.time()

    def save() -> None:
        done = [sid for sid in ids if sid in rows]
        arrays = {k: np.concatenate([rows[sid][k] for sid in done]) for k in rows[done[0]]}
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        save_file(arrays, str(tmp), metadata={"digest": digest, "ids": json.dumps(done)})
        tmp.replace(path)

    for n, sid in enumerate(todo, 1):
        sample = ds.load(sid)
        with tempfile.TemporaryDirectory(prefix="animallift-prior-") as tmp:
            img = Path(tmp) / "render.png"
            write_png(img, sample.image)
            values = predictor.run_stages(img)
        row = prior_inputs(model, fit, encoder_output(values["encode"]), values["recognize"], geo.breed_top_k)
        row["target"] = fit(sample.vertices).astype(np.float32)[None]
        row["species"] = np.array([SPECIES.index(sample.species)], np.int64)
        rows[sid] = row
        if n % save_every == 0 or n == len(todo):
            save()
        if progress:
            rate = n / max(time.time() - t0, 1e-9)
            print(f"\rfeatures {data.name}/{split}: {len(rows)}/{len(ids)} ({rate:.2f}/s)", end="", flush=True)
    if progress and todo:
        print()
    done = [sid for sid in ids if sid in rows]
    return {k: np.concatenate([rows[sid][k] for sid in done]) for k in rows[done[0]]}


def _concat(parts: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


# ---------------------------------------------------------------- training


def _replace_priors(batch: dict, rng: np.random.Generator, opts: PriorTrainOptions, std: np.ndarray,
                    learned: np.ndarray) -> dict:
    """A copy of ``batch`` with some readings replaced by sure ones (right animal + noise, or a wrong one)."""
    b = {k: v.copy() for k, v in batch.items()}
    n = len(b["target"])
    u = rng.random(n)
    right = u < opts.gt_prior_share
    wrong = (u >= opts.gt_prior_share) & (u < opts.gt_prior_share + opts.wrong_prior_share)
    k = len(SPECIES)
    for rows, is_right in ((np.flatnonzero(right), True), (np.flatnonzero(wrong), False)):
        if not len(rows):
            continue
        if is_right:
            src = rows
        else:  # another row of another species (when the batch has one)
            src = np.array([rng.choice(np.flatnonzero(b["species"] != b["species"][r]))
                            if (b["species"] != b["species"][r]).any() else r for r in rows])
        noise = rng.normal(0.0, opts.prior_noise, (len(rows), std.shape[0])) * std
        coeffs = batch["target"][src] + noise * learned
        b["breed_coeffs"][rows] = np.where(learned, coeffs, b["breed_coeffs"][rows])
        sure = rng.uniform(0.6, 1.0, len(rows))
        probs = np.full((len(rows), k), 0.0)
        probs[np.arange(len(rows)), batch["species"][src]] = 1.0
        probs = sure[:, None] * probs + (1 - sure[:, None]) / k
        mass = rng.uniform(0.6, 1.0, len(rows))
        b["rec_probs"][rows] = probs
        b["animal_mass"][rows, 0] = mass
        b["confidence"][rows, 0] = probs.max(axis=1) * mass
    return b


def train_prior(opts: PriorTrainOptions, features: dict[str, dict[str, np.ndarray]] | None = None) -> dict:
    """Train and write RUN/final; ``features`` {"train": rows, "val": rows} skips the feature builder."""
    import torch

    from animallift.canon.template import load_template
    from animallift.train._io import atomic_write_json
    from animallift.train.logs import LossLog
    from animallift.model.prior_geometry import PriorGeometryConfig, PriorGeometryHead, scale_free_vertices

    torch.manual_seed(opts.seed)
    rng = np.random.default_rng(opts.seed)
    claim_folder(opts.out, "pipeline train-prior")
    t0 = time.time()
    from animallift.evaluate.data import EvalDataset

    feats = dict(features or {})
    for split in () if features else ("train", "val"):
        have = [d for d in opts.data if EvalDataset(d).sample_ids(split)]
        if not have:
            raise InputError(f"no {split} samples in {', '.join(map(str, opts.data))}; build them with "
                             f"`pipeline datagen --only {split}`")
        feats[split] = _concat([extract_features(d, split, feature_file(opts.out, d, split), opts.pipeline,
                                                 opts.train_limit if split == "train" else opts.val_limit,
                                                 opts.progress) for d in have])
    t_feat = time.time() - t0
    tr, va = feats["train"], feats["val"]
    mean, std = tr["target"].mean(0), tr["target"].std(0)
    learned = std > 1e-4  # keys the data varies; the others pass through the confidence rule
    template = load_template()
    mean_v = torch.from_numpy(template.vertices.astype(np.float32))
    dirs = torch.from_numpy(template.shape_dirs.astype(np.float32))
    cfg = PriorGeometryConfig(feature_dim=tr["pooled"].shape[1], keys=tr["target"].shape[1], hidden=opts.hidden,
                              dropout=opts.dropout, feature_dropout=opts.feature_dropout,
                              use_feature=opts.use_feature, use_head=opts.use_head)
    head = PriorGeometryHead(cfg)
    head.set_coefficient_stats(torch.from_numpy(mean), torch.from_numpy(np.where(learned, std, 1.0)),
                               torch.from_numpy(learned))
    opt = torch.optim.AdamW(head.parameters(), lr=opts.lr, weight_decay=opts.weight_decay)
    warmup = max(1, opts.steps // 20)
    sched = torch.optim.lr_scheduler.LambdaLR(  # linear warm-up, cosine decay
        opt, lambda s: min(1.0, (s + 1) / warmup) * 0.5 * (1 + np.cos(np.pi * min(s, opts.steps) / opts.steps)))

    def to_t(b):
        return {k: torch.from_numpy(np.asarray(v, np.float32)) for k, v in b.items() if k in PRIOR_INPUTS}

    def loss_of(b) -> torch.Tensor:
        pred, _ = head(to_t(b))
        target = torch.from_numpy(b["target"].astype(np.float32))
        pred = torch.where(head.learned > 0, pred, target)  # keys not learned do not enter the loss
        return (scale_free_vertices(pred, mean_v, dirs) - scale_free_vertices(target, mean_v, dirs)
                ).norm(dim=-1).mean()

    log = LossLog(opts.out)
    log.truncate(0)
    best = (float("inf"), -1, None)
    n = len(tr["target"])
    for step in range(opts.steps + 1):
        if step % opts.val_every == 0 or step == opts.steps:
            head.eval()
            with torch.no_grad():
                v = float(loss_of(va))
            head.train()
            log.append({"step": step, "split": "val", "time_s": time.time() - t0, "vertex_l1": v})
            if v < best[0]:
                best = (v, step, {k: t.detach().clone() for k, t in head.state_dict().items()})
            if opts.progress:
                print(f"\rprior head: step {step}/{opts.steps}  val {v:.5f}  best {best[0]:.5f}@{best[1]}",
                      end="", flush=True)
        if step == opts.steps:
            break
        idx = rng.choice(n, size=min(opts.batch_size, n), replace=False)
        batch = _replace_priors({k: v[idx] for k, v in tr.items()}, rng, opts, np.where(learned, std, 0.0),
                                learned)
        loss = loss_of(batch)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        if step % 25 == 0:
            log.append({"step": step, "split": "train", "lr": sched.get_last_lr()[0], "time_s": time.time() - t0,
                        "vertex_l1": loss.item()})
    if opts.progress:
        print()
    log.plot()
    head.load_state_dict(best[2])
    save_prior_head(head, opts.out / "final")
    summary = {"options": {k: str(v) if isinstance(v, Path) else v for k, v in dataclasses.asdict(opts).items()},
               "train_rows": n, "val_rows": len(va["target"]), "learned_keys": int(learned.sum()),
               "best_val_vertex_l1": best[0], "best_step": best[1], "feature_s": round(t_feat, 1),
               "total_s": round(time.time() - t0, 1)}
    summary["options"]["data"] = [str(d) for d in opts.data]
    atomic_write_json(opts.out / "summary.json", summary)
    return summary


# ---------------------------------------------------------------- weights


def save_prior_head(head, folder: Path) -> None:
    from safetensors.torch import save_file

    from animallift.train._io import atomic_write_json

    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / "model.safetensors.tmp"
    save_file({k: v.contiguous() for k, v in head.state_dict().items()}, str(tmp))
    tmp.replace(folder / "model.safetensors")
    atomic_write_json(folder / "config.json", head.cfg.to_dict())
