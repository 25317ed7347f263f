"""``pipeline train``: phase 1 the texture autoencoder, phase 2 the heads jointly with the AE frozen.

RUN/ after a run:
    losses.jsonl, losses.csv, loss_curve.png     train rows every log_every steps (mean over those steps),
                                                 val rows every val_every steps
    val/step_NNNNNNN.png                         predictions next to ground truth (viz.py)
    checkpoints/step_NNNNNNN/, latest.json       model + optimiser + RNG state (checkpoints.py, state.py)
    final/                                       model.safetensors + config.json of the last step
    summary.json                                 first/last logged losses, steps/s, plan

Exact resume: the stream position (stream.py), AdamW moments, every RNG and the loss generator come back from
the newest checkpoint, and the learning rate is a pure function of the step (optim.py), so N steps equal
N/2 + resume N/2 bit for bit on one process (same thread count).
"""
from __future__ import annotations

import contextlib
import dataclasses
import random
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from animallift.errors import InputError
from animallift.folders import claim_folder
from animallift.train import distributed
from animallift.train._io import atomic_write_json
from animallift.train.augment import Augmenter, config_from_model
from animallift.train.checkpoints import latest_checkpoint, publish_final, save_run_checkpoint
from animallift.train.dataset import AnimalDataset
from animallift.train.logs import LossLog
from animallift.train.optim import StagePlan, apply_lr, make_optimizer, plan_from_config, trainable_mask
from animallift.train.spec import TargetSpec
from animallift.train.state import load_optimizer_state, read_train_state, set_rng_state
from animallift.train.stream import SampleStream, stream_loader
from animallift.train.viz import predict_for_sheet, write_sheet


@dataclass
class TrainOptions:
    """What ``pipeline train`` is told; the schedule itself comes from the config's ``train:`` section."""

    config: Path
    data: Path
    out: Path
    resume: bool = False
    steps: int | None = None
    """Total steps over both phases (keeps the configured phase and warm-up ratios); None: the config's."""
    seed: int | None = None
    """Replaces ``train.seed``."""
    device: str | None = None
    progress: bool = True
    val_samples: int = 4
    """Rows of the validation sheet."""
    val_batches: int = 2
    """Validation batches averaged per val row."""
    keep_checkpoints: int = 3
    stop_after: int | None = None
    """Stop (with a checkpoint) after this global step, as a time-limited job would; resume continues."""


def open_dataset(root: Path, split: str, spec: TargetSpec, template, augmenter=None):
    """A contracts §2 folder (has dataset.json) or the paper's released layout."""
    if (Path(root) / "dataset.json").is_file():
        return AnimalDataset(root, split, spec=spec, template=template, augmenter=augmenter)
    from animallift.train.paper_dataset import PaperDataset

    return PaperDataset(root, split, spec=spec, template=template, augmenter=augmenter)


def _to_device(batch: dict, device: torch.device) -> dict:
    return {k: (v.to(device, non_blocking=True) if torch.is_tensor(v) else v) for k, v in batch.items()}


def _config_dict(cfg) -> dict:
    from animallift.model import config_to_dict

    return config_to_dict(cfg)


def _resolve(opts: TrainOptions, template):
    """(cfg, model, plan, start step, resume state or None)."""
    from animallift.model import build_model, load_checkpoint, load_config

    cfg = load_config(opts.config)
    if opts.seed is not None:
        cfg.train = dataclasses.replace(cfg.train, seed=int(opts.seed))
    run = Path(opts.out)
    ckpt = latest_checkpoint(run)
    if opts.resume:
        if ckpt is None:
            raise InputError(f"{run} has no checkpoint to resume; start it without --resume")
        model = load_checkpoint(ckpt, template)
        tensors, meta = read_train_state(ckpt)
        if _config_dict(model.cfg) != _config_dict(cfg):
            raise InputError(f"--config {opts.config} differs from the config {run} was trained with; resume "
                             "with the same config (and --seed), or start a new --out")
        saved = StagePlan(**meta["extra"]["plan"])
        plan = plan_from_config(cfg.train, opts.steps) if opts.steps is not None else saved
        if plan.ae_steps != saved.ae_steps or plan.warmup_steps != saved.warmup_steps:
            raise InputError(f"--steps {opts.steps} changes the phase split or warm-up of {run} ({saved}); "
                             "resume with the original --steps")
        return cfg, model, plan, int(meta["step"]), (tensors, meta)
    if ckpt is not None:
        raise InputError(f"{run} already holds a run (latest step {ckpt.name}); pass --resume or pick a new --out")
    seed = int(cfg.train.seed)
    torch.manual_seed(seed)
    np.random.seed(seed % 2**32)
    random.seed(seed)
    return cfg, build_model(cfg, template), plan_from_config(cfg.train, opts.steps), 0, None


@torch.no_grad()
def ae_crop(batch: dict, side: int, seed: int, index: int) -> dict:
    """The batch's texture and UV mask cut to one random side×side window (multiple of 16 px), chosen from
    (seed, index) alone so a resumed run crops exactly as the uninterrupted one."""
    h, w = batch["texture"].shape[-2:]
    if side >= min(h, w):
        return batch
    rs = np.random.default_rng([seed, index, 0xAE])
    y = int(rs.integers(0, (h - side) // 16 + 1)) * 16
    x = int(rs.integers(0, (w - side) // 16 + 1)) * 16
    out = dict(batch)
    out["texture"] = batch["texture"][..., y:y + side, x:x + side]
    out["uv_mask"] = batch["uv_mask"][..., y:y + side, x:x + side]
    return out


@torch.no_grad()
def validate(model, val_ds, phase: str, step: int, uv_mask, batch_size: int, opts: TrainOptions, run: Path,
             device, seed: int) -> dict:
    """Mean val losses over ``opts.val_batches`` batches and the sheet PNG; global RNGs are left untouched."""
    from torch.utils.data import DataLoader

    was_training = model.training
    model.eval()
    with torch.random.fork_rng(devices=[device] if device.type == "cuda" else []):
        g = torch.Generator(device=device).manual_seed(seed + 1)  # same noise every time: comparable curves
        sums: dict[str, float] = {}
        n = 0
        first = None
        for i, batch in enumerate(DataLoader(val_ds, batch_size=batch_size, shuffle=False)):
            if i >= opts.val_batches:
                break
            batch = _to_device(batch, device)
            batch["uv_mask"] = uv_mask
            for k, v in model.losses(batch, phase, generator=g).items():
                sums[k] = sums.get(k, 0.0) + float(v)
            n += 1
            first = batch if first is None else first
        k = min(opts.val_samples, first["image"].shape[0])
        sheet_batch = {key: v[:k] for key, v in first.items() if torch.is_tensor(v) and v.shape[0] == first["image"].shape[0]}
        pred = predict_for_sheet(model, sheet_batch, phase, seed=seed)
        write_sheet(run / "val" / f"step_{step:07d}.png", {k: v.cpu() for k, v in sheet_batch.items()}, pred,
                    title=f"step {step} ({phase})")
    model.train(was_training)
    return {k: v / max(n, 1) for k, v in sums.items()}


def train(opts: TrainOptions, template=None) -> dict:
    """Run (or resume) training; returns the summary also written to RUN/summary.json."""
    from tqdm import tqdm

    info = distributed.setup(opts.device)
    run = claim_folder(opts.out, "pipeline train", legacy=("latest.json",))
    if template is None:
        from animallift.canon.template import load_template

        template = load_template()
    cfg, model, plan, start, resume = _resolve(opts, template)
    if plan.total <= 0:
        raise InputError("nothing to train: train.ae_steps + train.joint_steps (or --steps) is 0")
    tc = cfg.train
    if cfg.flow.descriptor and plan.joint_steps > 0 and opts.progress and info.is_main:
        print("note: flow.descriptor is set, so the joint phase trains the encoder and heads but not the texture "
              "flow; train that flow afterwards with `pipeline train-texture` (MODEL.md)", flush=True)
    device = info.device
    model.to(device).train()
    mask = trainable_mask(model)
    generator = torch.Generator(device=device).manual_seed(int(tc.seed) + 7)
    if resume is not None:
        tensors, meta = resume
        set_rng_state(tensors, meta["rng"])
        generator.set_state(torch.tensor(meta["extra"]["generator_state"], dtype=torch.uint8))

    spec = TargetSpec.from_model_config(cfg)
    augmenter = Augmenter(config_from_model(tc.augment))
    train_ds = open_dataset(opts.data, "train", spec, template, augmenter)
    try:
        val_ds = open_dataset(opts.data, "val", spec, template)
    except InputError:
        val_ds = None  # no val split: training still runs, without val rows or sheets
    fur = getattr(model, "fur", None)
    if resume is None and ((fur is not None and getattr(fur, "mean_prior", False)) or model.geometry.species):
        from animallift.train.feature_cache import load_head_targets
        from animallift.train.heads import set_priors

        set_priors(model, load_head_targets(train_ds, opts.progress and info.is_main, list(cfg.geometry.species)))
    uv_mask = torch.from_numpy(np.asarray(template.uv_mask(spec.texture_res), dtype=bool))[None, None].to(device)
    accum, batch = max(1, int(tc.grad_accum)), int(tc.batch_size)
    stream = SampleStream(train_ds, int(tc.seed), augment=True)

    log = LossLog(run)
    if info.is_main:
        log.truncate(start + 1)  # rows up to the checkpoint step stay; later ones are redone
    bar = tqdm(total=plan.total, initial=start, disable=not (opts.progress and info.is_main), desc="train",
               dynamic_ncols=True)
    optimizer, net, phase_now = None, None, None
    sums: dict[str, float] = {}
    since_log, t_start, t_last = 0, time.perf_counter(), time.perf_counter()
    last_ckpt = None
    first_logged: dict[str, float] = {}
    stop = plan.total if opts.stop_after is None else min(plan.total, int(opts.stop_after))
    loader = stream_loader(stream, start * accum, stop * accum, batch, int(tc.num_workers), info.rank,
                           info.world_size, pin_memory=device.type == "cuda")
    batches = iter(loader)
    for step in range(start, stop):
        phase = plan.phase_at(step)
        if phase != phase_now:
            optimizer = make_optimizer(model, phase, tc, mask)
            if resume is not None and step == start and resume[1].get("phase", resume[1].get("stage")) == phase \
                    and "optimizer" in resume[1]:  # "stage": the name in runs written before it was "phase"
                load_optimizer_state(optimizer, resume[0], resume[1]["optimizer"])
            net, phase_now = distributed.wrap(model, info), phase
        lr = apply_lr(optimizer, plan, step)
        for a in range(accum):
            mb = _to_device(next(batches), device)
            mb["uv_mask"] = uv_mask
            if phase == "ae" and int(getattr(tc, "ae_crop", 0) or 0) > 0:
                mb = ae_crop(mb, int(tc.ae_crop), int(tc.seed), step * accum + a)
            sync = net.no_sync() if info.enabled and a < accum - 1 else contextlib.nullcontext()
            with sync:
                losses = net(mb, phase, generator)
                (losses["total"] / accum).backward()
            for k, v in losses.items():
                sums[k] = sums.get(k, 0.0) + float(v.detach()) / accum
        params = [p for g in optimizer.param_groups for p in g["params"]]
        gnorm = torch.nn.utils.clip_grad_norm_(params, float(tc.grad_clip) if tc.grad_clip > 0 else float("inf"))
        sums["grad_norm"] = sums.get("grad_norm", 0.0) + float(gnorm)
        optimizer.step()
        optimizer.zero_grad(set_to_none=True)
        since_log += 1
        done = step + 1
        boundary = done == plan.total or done == plan.ae_steps
        if info.is_main and (done % max(1, int(tc.log_every)) == 0 or boundary):
            now = time.perf_counter()
            row = {k: v / since_log for k, v in sums.items()}
            for k, v in row.items():
                first_logged.setdefault(f"{phase}/{k}", v)
            log.append({"step": done, "phase": phase, "split": "train", "lr": lr,
                        "time_s": round(now - t_last, 4), **row})
            bar.set_postfix(phase=phase, total=f"{row['total']:.4g}", lr=f"{lr:.2e}")
            sums, since_log, t_last = {}, 0, now
        if info.is_main and val_ds is not None and (done % max(1, int(tc.val_every)) == 0 or boundary):
            vals = validate(model, val_ds, phase, done, uv_mask, batch, opts, run, device, int(tc.seed))
            log.append({"step": done, "phase": phase, "split": "val", "lr": lr, **vals})
            if done != stop:  # the last one is drawn after the loop
                log.plot()
        if done % max(1, int(tc.ckpt_every)) == 0 or boundary or done == stop:
            if info.is_main:
                extra = {"plan": dataclasses.asdict(plan), "seed": int(tc.seed), "world_size": info.world_size}
                last_ckpt = save_run_checkpoint(run, model, optimizer, done, phase, extra, generator,
                                                opts.keep_checkpoints)
                log.write_csv()
            distributed.barrier(info)
        bar.update(1)
    bar.close()
    summary = {"steps": plan.total, "resumed_from": start, "stopped_at": stop, "plan": dataclasses.asdict(plan),
               "seconds": round(time.perf_counter() - t_start, 2)}
    if info.is_main:
        summary["steps_per_s"] = round((stop - start) / max(summary["seconds"], 1e-9), 3)
        summary["last"] = {f"{r['phase']}/{k}": v for r in log.rows if r.get("split") == "train"
                           for k, v in r.items() if isinstance(v, float) and k not in ("lr", "time_s")}
        summary["first"] = first_logged
        if last_ckpt is not None and stop == plan.total:
            summary["final"] = str(publish_final(run, last_ckpt))
        log.plot()
        atomic_write_json(run / "summary.json", summary)
    distributed.teardown(info)
    return summary
