"""``pipeline train-heads``: train the geometry and fur heads on cached tokens of a frozen encoder.

Phase 3 of the CPU recipe (MODEL.md). Phase 2 (``pipeline train``) adapts the encoder and trains the texture flow,
but a joint step costs ~3.4 s on 2 CPU cores, so it sees each sample only a few times. Here the encoder of the
phase-2 checkpoint is frozen, every training sample is encoded once per augmented view (feature_cache.py), and
the two regression heads train for many epochs on those tokens at a fraction of the cost. The objective is the
joint phase's own head objective (``AnimalLiftModel.head_losses``); everything else in the checkpoint (encoder,
colour token, texture flow, autoencoder) is copied unchanged.

RUN/ after a run:
    feature_cache/{train,val}.safetensors   cached tokens (rebuilt when the checkpoint, ids, views or seed change)
    losses.jsonl, losses.csv, loss_curve.png
    final/          each head at the step of its lowest validation loss (model selection on val, never test)
    summary.json    options, timings, the selected step of each head, the priors set, first/last/val losses
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from animallift.errors import InputError
from animallift.folders import claim_folder
from animallift.train._io import atomic_write_json
from animallift.train.augment import Augmenter, config_from_model
from animallift.train.dataset import AnimalDataset
from animallift.train.feature_cache import cache_key, cached_tokens, encode_split, load_head_targets
from animallift.train.logs import LossLog
from animallift.train.optim import StagePlan
from animallift.train.spec import TargetSpec

HEADS = ("geometry", "fur")


@dataclass
class HeadTrainOptions:
    init: Path
    """Checkpoint to start from (a `pipeline train` final/ or the shipped weights); its encoder is frozen."""
    data: Path
    out: Path
    config: Path | None = None
    """Architecture of the result (e.g. configs/cpu.yaml); None keeps the init checkpoint's. Tensors whose name
    and shape match are copied from --init, the rest of the geometry/fur heads start fresh; the encoder, colour,
    flow and autoencoder sections must equal the checkpoint's."""
    steps: int = 4000
    batch_size: int = 32
    lr: float = 3e-4
    weight_decay: float = 0.01
    warmup_steps: int = 100
    grad_clip: float = 1.0
    views: int = 4
    """Augmented views per training sample in the token cache (each costs one encoder forward, once)."""
    heads: tuple[str, ...] = HEADS
    """Which heads train; the others keep the --init (or --config-rebuilt) weights."""
    select: dict[str, str] | None = None
    """Val loss that picks each head's published step; None: {"geometry": "mesh", "fur": "fur"} (the heads'
    own objectives). "shape" selects the geometry on proportions alone, the val proxy of CD-L1."""
    seed: int = 0
    val_every: int = 250
    log_every: int = 25
    progress: bool = True
    device: str | None = None
    threads: int | None = None


FROZEN_SECTIONS = ("image_size", "encoder", "color", "autoencoder", "flow")


def rebuild_with_config(init_model, config: Path, template):
    """A model of ``config`` carrying every tensor of ``init_model`` whose name and shape match; returns
    (model, names of the tensors that start fresh)."""
    from animallift.model import build_model, config_to_dict, load_config

    cfg = load_config(config)
    a, b = config_to_dict(cfg), config_to_dict(init_model.cfg)
    # flow.descriptor and flow.context may differ: that flow (and its AE) are trained afterwards by
    # `pipeline train-texture` (MODEL.md's recipe), so here it is copied where shapes match, else starts fresh
    texture_keys = ("descriptor", "context")
    a, b = ({**d, "flow": {k: v for k, v in d.get("flow", {}).items() if k not in texture_keys}} for d in (a, b))
    changed = [k for k in FROZEN_SECTIONS if a.get(k) != b.get(k)]
    if changed:
        raise InputError(f"--config {config} changes {', '.join(changed)} of the --init checkpoint; head training "
                         "keeps those frozen, so retrain them with `pipeline train` instead")
    model = build_model(cfg, template)
    src = init_model.state_dict()
    fresh = []
    with torch.no_grad():
        for name, tensor in model.state_dict().items():
            if name in src and src[name].shape == tensor.shape:
                tensor.copy_(src[name])
            else:
                fresh.append(name)
    model.checkpoint_meta = init_model.checkpoint_meta
    return model, fresh


def mean_groom(targets) -> tuple[torch.Tensor, torch.Tensor]:
    """Mean offsets [Hf,Wf,S-1,3] metres and mean density [Hf,Wf] over a split (furless cells count as 0, as
    in the mean-groom baseline of `pipeline eval`)."""
    acc = np.zeros(targets.fur_q.shape[1:], np.float64)
    for i in range(len(targets)):
        acc += targets.fur_q[i].astype(np.float32) * targets.fur_scale[i].reshape(1, 1, 1, 3)
    n = max(len(targets), 1)
    return (torch.from_numpy((acc / n).astype(np.float32)),
            torch.from_numpy(targets.density.astype(np.float64).mean(0).astype(np.float32)))


def species_means(targets, k: int) -> torch.Tensor:
    """Mean training mesh of each species [k,N,3] (the global mean for a species without samples)."""
    out = np.repeat(targets.vertices.mean(0, dtype=np.float64)[None], k, axis=0)
    for i in range(k):
        sel = targets.species == i
        if sel.any():
            out[i] = targets.vertices[sel].mean(0, dtype=np.float64)
    return torch.from_numpy(out.astype(np.float32))


def set_priors(model, targets, fresh: bool = True) -> list[str]:
    """Set the data priors the config asks for (fur mean groom, geometry species means) from a training
    split's targets; with ``fresh`` False only those still all zero. Returns the names of the priors set."""
    done = []
    fur = getattr(model, "fur", None)
    if fur is not None and getattr(fur, "mean_prior", False) and (fresh or not bool(fur.mean_offsets.any())):
        offsets, density = mean_groom(targets)
        fur.set_mean_prior(offsets.to(fur.mean_offsets.device), density.to(fur.mean_offsets.device))
        done.append("fur.mean_prior")
    geo = model.geometry
    if geo.species and (fresh or not bool(geo.species_offsets.any())):
        geo.set_species_prior(species_means(targets, geo.species))
        done.append("geometry.species")
    return done


def _head_state(model, name: str) -> dict[str, torch.Tensor]:
    return {k: v.detach().clone() for k, v in getattr(model, name).state_dict().items()}


def _trainable(model, heads=HEADS) -> list[torch.nn.Parameter]:
    for p in model.parameters():
        p.requires_grad_(False)
    params = []
    for name in heads:
        head = getattr(model, name, None)
        if head is not None:
            for p in head.parameters():
                p.requires_grad_(True)
                params.append(p)
    if not params:
        raise InputError("the checkpoint has neither a geometry nor a fur head to train")
    return params


@torch.no_grad()
def evaluate_heads(model, tokens: torch.Tensor, sample: torch.Tensor, targets, batch_size: int,
                   device, heads: tuple[str, ...] = HEADS) -> dict[str, float]:
    """Mean head losses over every cached view (eval mode: no dropout)."""
    was = model.training
    model.eval()
    sums: dict[str, float] = {}
    n = 0
    for s in range(0, tokens.shape[0], batch_size):
        rows = sample[s:s + batch_size].numpy()
        batch = {k: v.to(device) for k, v in targets.batch(rows).items()}
        tok = tokens[s:s + batch_size].to(device, torch.float32)
        out = model.head_losses(tok, batch, heads)
        if "species" in batch and model.geometry.species and "geometry" in heads:
            logits = model.geometry.offsets_and_logits(tok)[1]
            out["species_acc"] = (logits.argmax(-1) == batch["species"]).float().mean()
        for k, v in out.items():
            sums[k] = sums.get(k, 0.0) + float(v) * len(rows)
        n += len(rows)
    model.train(was)
    return {k: v / max(n, 1) for k, v in sums.items()}


def train_heads(opts: HeadTrainOptions, template=None) -> dict:
    from tqdm import tqdm

    from animallift.model import load_checkpoint, save_checkpoint

    if opts.steps <= 0 or opts.batch_size <= 0 or opts.views <= 0:
        raise InputError("--steps, --batch-size and --views must be positive")
    if opts.threads:
        torch.set_num_threads(int(opts.threads))
    if template is None:
        from animallift.canon.template import load_template

        template = load_template()
    init = Path(opts.init)
    if not (init / "model.safetensors").is_file():
        raise InputError(f"{init} holds no model.safetensors; pass --init DIR of a `pipeline train` checkpoint")
    run = claim_folder(opts.out, "pipeline train-heads", legacy=("feature_cache",))
    if (run / "final").exists():
        raise InputError(f"{run} already holds a finished head run; pick a new --out")
    device = torch.device(opts.device or ("cuda" if torch.cuda.is_available() else "cpu"))
    model = load_checkpoint(init, template)
    fresh: list[str] = []
    if opts.config is not None:
        model, fresh = rebuild_with_config(model, Path(opts.config), template)
    model = model.to(device)
    inference_only = bool(model.checkpoint_meta.get("omitted_for_inference"))
    half = model.checkpoint_meta.get("storage_dtype") == "float16"
    cfg = model.cfg
    spec = TargetSpec.from_model_config(cfg)
    augment = config_from_model(cfg.train.augment)
    train_ds = AnimalDataset(opts.data, "train", spec=spec, template=template, augmenter=Augmenter(augment))
    val_ds = AnimalDataset(opts.data, "val", spec=spec, template=template)

    t0 = time.perf_counter()
    caches = {}
    for name, ds, views, aug in (("train", train_ds, opts.views, augment), ("val", val_ds, 1, None)):
        key = cache_key(model, ds, views, opts.seed, aug)
        caches[name] = cached_tokens(run / "feature_cache" / f"{name}.safetensors", key,
                                     lambda ds=ds, views=views: encode_split(model, ds, views, opts.seed,
                                                                             progress=opts.progress, device=device))
    species = list(cfg.geometry.species)
    targets = {"train": load_head_targets(train_ds, opts.progress, species),
               "val": load_head_targets(val_ds, opts.progress, species)}
    prep_s = time.perf_counter() - t0

    fresh_priors = {"fur.mean_offsets", "geometry.species_offsets"} & set(fresh)
    priors = set_priors(model, targets["train"], fresh=False) if not fresh_priors else set_priors(model, targets["train"])
    unknown = sorted(set(opts.heads) - set(HEADS))
    if unknown or not opts.heads:
        raise InputError(f"--heads takes a comma list of {', '.join(HEADS)}; got {', '.join(opts.heads) or 'nothing'}")
    params = _trainable(model, opts.heads)
    model.train()
    optimizer = torch.optim.AdamW(params, lr=opts.lr, weight_decay=opts.weight_decay)
    plan = StagePlan(ae_steps=0, joint_steps=opts.steps, warmup_steps=opts.warmup_steps)
    tokens, sample = caches["train"]
    rng = np.random.default_rng(np.random.SeedSequence([int(opts.seed), 0x4EAD]))
    order, pos = rng.permutation(tokens.shape[0]), 0
    log = LossLog(run)
    log.truncate(0)
    # model selection per head on its own val loss: the heads read the same frozen tokens independently, so
    # the geometry of one step and the fur of another make a consistent model
    select = {"geometry": "mesh", "fur": "fur", **(opts.select or {})}
    criteria = {name: select[name] for name in opts.heads if getattr(model, name, None) is not None}
    vals = evaluate_heads(model, *caches["val"], targets["val"], 64, device, opts.heads)
    missing = sorted(f"{k}={v}" for k, v in criteria.items() if v not in vals)
    if missing:
        raise InputError(f"selection loss {', '.join(missing)} is not a val loss of this model; use one of "
                         f"{', '.join(sorted(vals))}")
    log.append({"step": 0, "phase": "heads", "split": "val", "lr": 0.0, **vals})
    best = {name: {"step": 0, "loss": vals[key], "state": _head_state(model, name)} for name, key in criteria.items()}
    first: dict[str, float] = {}
    sums: dict[str, float] = {}
    since, t_train, t_last = 0, time.perf_counter(), time.perf_counter()
    bar = tqdm(total=opts.steps, desc="train-heads", disable=not opts.progress, dynamic_ncols=True)
    for step in range(opts.steps):
        if pos + opts.batch_size > len(order):
            order, pos = rng.permutation(tokens.shape[0]), 0
        pick = order[pos:pos + opts.batch_size]
        pos += opts.batch_size
        lr = opts.lr * plan.lr_factor(step)
        for g in optimizer.param_groups:
            g["lr"] = lr
        batch = {k: v.to(device) for k, v in targets["train"].batch(sample[pick].numpy()).items()}
        losses = model.head_losses(tokens[pick].to(device, torch.float32), batch, opts.heads)
        losses["total"].backward()
        gnorm = torch.nn.utils.clip_grad_norm_(params, opts.grad_clip if opts.grad_clip > 0 else float("inf"))
        optimizer.step()
        optimizer.zero_grad(set_to_none=True)
        for k, v in losses.items():
            sums[k] = sums.get(k, 0.0) + float(v.detach())
        sums["grad_norm"] = sums.get("grad_norm", 0.0) + float(gnorm)
        since += 1
        done = step + 1
        if done % opts.log_every == 0 or done == opts.steps:
            now = time.perf_counter()
            row = {k: v / since for k, v in sums.items()}
            for k, v in row.items():
                first.setdefault(k, v)
            log.append({"step": done, "phase": "heads", "split": "train", "lr": lr, "time_s": round(now - t_last, 4),
                        **row})
            bar.set_postfix(total=f"{row['total']:.4g}")
            sums, since, t_last = {}, 0, now
        if done % opts.val_every == 0 or done == opts.steps:
            vals = evaluate_heads(model, *caches["val"], targets["val"], 64, device, opts.heads)
            log.append({"step": done, "phase": "heads", "split": "val", "lr": lr, **vals})
            log.plot()
            for name, key in criteria.items():
                if vals[key] < best[name]["loss"]:
                    best[name] = {"step": done, "loss": vals[key], "state": _head_state(model, name)}
        bar.update(1)
    bar.close()
    train_s = time.perf_counter() - t_train
    for name in criteria:
        getattr(model, name).load_state_dict(best[name]["state"])
    selected = {name: best[name]["step"] for name in criteria}
    best_val = evaluate_heads(model, *caches["val"], targets["val"], 64, device, opts.heads)
    final = run / "final"
    save_checkpoint(final, model, extra={"selected_steps": selected, "init": str(init), "priors": priors},
                    half=half, inference_only=inference_only)
    log.plot()
    summary = {"options": {k: (str(v) if isinstance(v, Path) else v) for k, v in dataclasses.asdict(opts).items()},
               "fresh_tensors": fresh, "train_views": int(tokens.shape[0]), "train_samples": len(train_ds), "val_samples": len(val_ds),
               "prep_seconds": round(prep_s, 1), "train_seconds": round(train_s, 1),
               "steps_per_s": round(opts.steps / max(train_s, 1e-9), 3), "selected_steps": selected,
               "priors": priors, "best_val": best_val, "first_train": first,
               "last_train": next(({k: v for k, v in r.items() if isinstance(v, float)} for r in reversed(log.rows)
                                   if r.get("split") == "train"), {}),
               "final": str(final)}
    atomic_write_json(run / "summary.json", summary)
    return summary
