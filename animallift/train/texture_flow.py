"""``pipeline train-texture``: the texture autoencoder, then the coat-descriptor-conditioned texture flow on cached
features (issue 11).

Three phases, each resumable and skipped when done:
1. ``ae`` — a fresh texture AE (the architecture of ``--config``) on random crops of the training textures;
   validation PSNR over the UV-occupied texels of full-size val textures. The AE encoder stays in every training
   checkpoint (only `save_checkpoint(..., inference_only=True)` drops it for shipping).
2. ``context`` — every training/val render once through the frozen encoder of ``--init`` on the pipeline's own
   model input (:func:`animallift.preprocess.model_input` around the render's exact mask) and its coat descriptor
   (:func:`animallift.photo.coat_colour.animal_descriptor`: the same code that reads a photo under the
   recognizer's mask). Independent of the AE, so it can run in a second process beside phase 1.
3. ``flow`` — the AE latents of the GT textures are cached, and a fresh flow UNet trains on (context, descriptor,
   latent) rows: the joint phase's own texture objective (:meth:`AnimalLiftModel.texture_flow_loss`, CFG dropout
   of context and descriptor together). Every ``val_every`` steps: the val flow loss and the real metric — UV L1
   of textures sampled by the inference path (:meth:`AnimalLiftModel.sample_latent_from_context`, then
   ``decode_texture``) against the GT on the first ``val_textures`` val samples. The published flow is the one
   of the lowest val UV L1 (model selection on val, never test).

RUN/ after a run:
    ae/            AE checkpoints (checkpoints/step_*, latest.json), losses.jsonl/csv, loss_curve.png
    cache/         context.{train,val}.safetensors, latent.{train,val}.safetensors (keyed; rebuilt on change)
    flow/          flow checkpoints, losses, loss_curve.png, val_sheet.png (GT | sampled, first val samples)
    best/          the checkpoint of the lowest val UV L1
    final/         = best: the --init network with the new AE and flow (AE encoder kept)
    summary.json   options, timings, AE PSNR, the selected step, val curve
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from animallift.errors import InputError
from animallift.folders import claim_folder
from animallift.train._io import atomic_write_json, read_json

PHASES = ("ae", "context", "flow")
CACHE_FORMAT = "animallift-texture-cache-1"


@dataclass
class TextureTrainOptions:
    init: Path
    """Checkpoint whose encoder (frozen) gives the flow's context and whose other tensors are kept (e.g. the
    shipped animallift/weights/cpu)."""
    data: Path
    out: Path
    config: Path
    """Architecture of the result: must equal --init's in image_size, encoder and color; its autoencoder and
    flow sections (e.g. flow.descriptor: true) are built fresh and trained here."""
    phases: tuple[str, ...] = PHASES
    ae_steps: int = 1500
    ae_batch: int = 8
    ae_crop: int = 128
    ae_lr: float = 5e-4
    ae_val_every: int = 250
    flow_steps: int = 3000
    batch_size: int = 16
    lr: float = 3e-4
    weight_decay: float = 0.01
    warmup_steps: int = 100
    grad_clip: float = 1.0
    val_every: int = 250
    val_textures: int = 24
    """Val samples whose sampled texture is scored at each validation (UV L1; each costs sample_steps passes)."""
    sample_steps: int = 8
    cfg_scale: float = 3.0
    train_limit: int | None = None
    val_limit: int | None = None
    seed: int = 0
    ckpt_every: int = 250
    progress: bool = True
    threads: int | None = None


# ----------------------------------------------------------------------------------------------- the model
def build_texture_model(init: Path, config: Path, template):
    """The --init network rebuilt with ``config``: every tensor outside the AE and the flow copied, the AE and
    the flow fresh. InputError when the config changes what the copied parts or the cached context depend on."""
    from animallift.model import build_model, config_to_dict, load_checkpoint, load_config

    base = load_checkpoint(init, template)
    cfg = load_config(config)
    a, b = config_to_dict(cfg), config_to_dict(base.cfg)
    changed = [k for k in ("image_size", "encoder", "color", "geometry", "fur") if a.get(k) != b.get(k)]
    if changed:
        raise InputError(f"--config {config} changes {', '.join(changed)} of --init {init}; texture training "
                         "keeps those as they are, so give a config that differs only in autoencoder/flow/train")
    model = build_model(cfg, template)
    src = base.state_dict()
    with torch.no_grad():
        for name, tensor in model.state_dict().items():
            if not name.startswith(("ae.", "flow.")) and name in src and src[name].shape == tensor.shape:
                tensor.copy_(src[name])
    model.checkpoint_meta = getattr(base, "checkpoint_meta", None)
    return model


def _uv_mask(template, res: int) -> torch.Tensor:
    return torch.from_numpy(np.asarray(template.uv_mask(res), dtype=np.float32))[None, None]


def _textures(ds, rows) -> torch.Tensor:
    return torch.from_numpy(np.stack([ds.load_images(int(i), ("texture",))["texture"] for i in rows])) \
        .permute(0, 3, 1, 2).float().div(255.0)


def _per_texture(metric, pred: torch.Tensor, target: torch.Tensor, mask: torch.Tensor) -> float:
    """Mean over a batch [B,3,H,W] of `pipeline eval`'s per-texture metric (animallift.evaluate.texture) under
    the UV mask [1,1,H,W], so training reports what the evaluation reports."""
    m = mask[0, 0].numpy() > 0.5
    p, g = pred.permute(0, 2, 3, 1).numpy(), target.permute(0, 2, 3, 1).numpy()
    return float(np.mean([metric(p[i], g[i], m) for i in range(len(p))]))


def masked_psnr(pred: torch.Tensor, target: torch.Tensor, mask: torch.Tensor) -> float:
    """Mean PSNR (dB) of a batch of textures over the UV-occupied texels."""
    from animallift.evaluate.texture import masked_psnr as psnr

    return _per_texture(psnr, pred, target, mask)


def masked_l1(pred: torch.Tensor, target: torch.Tensor, mask: torch.Tensor) -> float:
    """Mean UV L1 (the eval's tex_l1) of a batch of textures."""
    from animallift.evaluate.texture import masked_l1 as l1

    return _per_texture(l1, pred, target, mask)


# ------------------------------------------------------------------------------------------- training loop
class _Phase:
    """One resumable optimisation loop: AdamW, linear warm-up then cosine decay, checkpoints in RUN/<name>/."""

    def __init__(self, run: Path, name: str, model, params, lr: float, steps: int, opts: TextureTrainOptions,
                 template):
        from animallift.train.logs import LossLog

        self.dir = run / name
        self.dir.mkdir(parents=True, exist_ok=True)
        self.name, self.model, self.params, self.lr, self.steps, self.opts = name, model, params, lr, steps, opts
        self.template = template
        self.opt = torch.optim.AdamW(params, lr=lr, weight_decay=opts.weight_decay)
        self.log = LossLog(self.dir)
        self.generator = torch.Generator().manual_seed(opts.seed + (0 if name == "ae" else 1))
        self.step = 0

    def resume(self) -> bool:
        """Load the phase's latest checkpoint (weights of the trained module, optimiser, RNG); True if any."""
        from animallift.model import load_checkpoint
        from animallift.train.checkpoints import latest_checkpoint
        from animallift.train.state import load_optimizer_state, read_train_state, set_rng_state

        latest = latest_checkpoint(self.dir)
        if latest is None:
            return False
        saved = load_checkpoint(latest, self.template)
        part = "ae" if self.name == "ae" else "flow"
        getattr(self.model, part).load_state_dict(getattr(saved, part).state_dict())
        if self.name == "flow":
            self.model.ae.load_state_dict(saved.ae.state_dict())
        tensors, meta = read_train_state(latest)
        load_optimizer_state(self.opt, tensors, meta["optimizer"])
        set_rng_state(tensors, meta["rng"])
        extra = meta.get("extra", {})
        if "generator_state" in extra:
            self.generator.set_state(torch.tensor(extra["generator_state"], dtype=torch.uint8))
        self.step = int(meta["step"])
        self.log.truncate(self.step + 1)
        return True

    def lr_at(self, step: int) -> float:
        """Linear warm-up then cosine to 0 over the phase (the schedule of `pipeline train`'s phases)."""
        from animallift.train.optim import StagePlan

        return self.lr * StagePlan(0, self.steps, self.opts.warmup_steps).lr_factor(step)

    def update(self, loss: torch.Tensor) -> None:
        for g in self.opt.param_groups:
            g["lr"] = self.lr_at(self.step)
        self.opt.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.params, self.opts.grad_clip)
        self.opt.step()
        self.step += 1

    def checkpoint(self, extra: dict | None = None) -> Path:
        from animallift.train.checkpoints import save_run_checkpoint

        return save_run_checkpoint(self.dir, self.model, self.opt, self.step, self.name, extra or {},
                                   self.generator)


def _say(opts: TextureTrainOptions, msg: str) -> None:
    if opts.progress:
        print(msg, flush=True)


def train_ae(model, train_ds, val_ds, template, opts: TextureTrainOptions) -> dict:
    """Phase 1 -> {"steps", "val_psnr" (last), "seconds"}."""
    from animallift.train.loop import ae_crop

    model.set_phase("ae")
    ph = _Phase(opts.out, "ae", model, list(model.ae.parameters()), opts.ae_lr, opts.ae_steps, opts, template)
    ph.resume()
    uv = _uv_mask(template, model.cfg.autoencoder.resolution)
    val_rows = np.arange(min(16, len(val_ds)))
    val_tex = _textures(val_ds, val_rows)
    t0, psnr = time.time(), None
    while ph.step < opts.ae_steps:
        rows = np.random.default_rng([opts.seed, ph.step]).integers(0, len(train_ds), opts.ae_batch)
        batch = ae_crop({"texture": _textures(train_ds, rows), "uv_mask": uv}, opts.ae_crop, opts.seed, ph.step)
        model.train()
        loss = model.losses(batch, "ae", ph.generator)
        ph.update(loss["total"])
        row = {"step": ph.step, "phase": "ae", "train/ae": loss["ae"].item(), "lr": ph.lr_at(ph.step - 1)}
        if ph.step % opts.ae_val_every == 0 or ph.step == opts.ae_steps:
            model.eval()
            with torch.no_grad():
                recon = torch.cat([model.ae(val_tex[i:i + 4])[0].clamp(0, 1) for i in range(0, len(val_tex), 4)])
            psnr = masked_psnr(recon, val_tex, uv)
            row["val/psnr"] = psnr
            row["val/l1"] = masked_l1(recon, val_tex, uv)
            ph.checkpoint({"val_psnr": psnr})
            ph.log.write_csv()
            ph.log.plot()
            _say(opts, f"ae step {ph.step}/{opts.ae_steps}: train {row['train/ae']:.4f}, val PSNR {psnr:.2f} dB, "
                       f"L1 {row['val/l1']:.4f} ({time.time() - t0:.0f} s)")
        ph.log.append(row)
    return {"steps": ph.step, "val_psnr": psnr, "seconds": round(time.time() - t0, 1)}


# ---------------------------------------------------------------------------------------------- the caches
def _cache_key(kind: str, ids: list[str], parts: dict) -> str:
    return hashlib.sha256(json.dumps({"format": CACHE_FORMAT, "kind": kind, "ids": ids, **parts},
                                     sort_keys=True).encode()).hexdigest()[:32]


def _read_cache(path: Path, key: str) -> dict[str, torch.Tensor] | None:
    from safetensors import safe_open
    from safetensors.torch import load_file

    if not path.is_file():
        return None
    with safe_open(str(path), "pt") as f:
        if (f.metadata() or {}).get("key") != key:
            return None
    return load_file(str(path))


def _write_cache(path: Path, tensors: dict[str, torch.Tensor], key: str) -> None:
    from safetensors.torch import save

    from animallift.train._io import atomic_write_bytes

    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(path, save({k: v.contiguous() for k, v in tensors.items()},
                                  metadata={"key": key, "format": CACHE_FORMAT}))


def context_cache(model, ds, split: str, opts: TextureTrainOptions) -> dict[str, torch.Tensor]:
    """{"context" float16 [n,Lc,D], "descriptor" float32 [n,35]} of a split (built once, keyed on the encoder's
    weights, the sample ids and their image bytes)."""
    from animallift.photo.coat_colour import animal_descriptor
    from animallift.train.feature_cache import encoder_digest, images_digest, module_digest
    from animallift.photo.mask import mask_bbox
    from animallift.preprocess import model_input

    ids = ds.ids
    # the image and the exact mask (crop box, descriptor) of every sample
    key = _cache_key("context", ids, {"images": images_digest(ds), "encoder": encoder_digest(model),
                                      "color": module_digest(model.color) if model.color is not None else "",
                                      "fill": 0.65, "size": model.cfg.image_size,
                                      "flow_context": model.cfg.flow.context})
    path = opts.out / "cache" / f"context.{split}.safetensors"
    cached = _read_cache(path, key)
    if cached is not None:
        return cached
    model.eval()
    ctx, desc, t0 = [], [], time.time()
    for i in range(len(ds)):
        pics = ds.load_images(i)
        rgb = pics["image"].astype(np.float32) / 255.0
        box = mask_bbox(pics["mask"].astype(np.float32) / 255.0) or (0.0, 0.0, rgb.shape[1], rgb.shape[0])
        x, _ = model_input(rgb, box, 0.65, model.cfg.image_size)
        with torch.inference_mode():
            ctx.append(model.flow_context(model.encode(torch.from_numpy(x)[None]))[0].half())
        desc.append(torch.from_numpy(animal_descriptor(rgb, pics["mask"]).to_array()))
        if (i + 1) % 50 == 0:
            _say(opts, f"context {split}: {i + 1}/{len(ds)} ({time.time() - t0:.0f} s)")
    out = {"context": torch.stack(ctx), "descriptor": torch.stack(desc)}
    _write_cache(path, out, key)
    return out


def latent_cache(model, ds, split: str, opts: TextureTrainOptions) -> torch.Tensor:
    """AE latents float32 [n,C,h,w] of a split's GT textures (keyed on the AE encoder and the texture bytes)."""
    from animallift.imaging import file_digest
    from animallift.train.feature_cache import module_digest

    ids = ds.ids
    key = _cache_key("latent", ids, {"textures": [file_digest(ds.root / "samples" / i / "texture.png") for i in ids],
                                     "ae": module_digest(model.ae)})
    path = opts.out / "cache" / f"latent.{split}.safetensors"
    cached = _read_cache(path, key)
    if cached is not None:
        return cached["latent"]
    model.eval()
    zs = []
    with torch.inference_mode():
        for s in range(0, len(ds), 8):
            zs.append(model.encode_texture(_textures(ds, range(s, min(len(ds), s + 8)))))
    z = torch.cat(zs)
    _write_cache(path, {"latent": z}, key)
    return z


# -------------------------------------------------------------------------------------------------- phase 3
def sample_textures(model, ctx: torch.Tensor, desc: torch.Tensor, opts: TextureTrainOptions) -> torch.Tensor:
    """The inference path on cached rows: sample latents (seed 0, as the texture_flow stage) and decode."""
    out = []
    for s in range(0, ctx.shape[0], 4):
        z = model.sample_latent_from_context(ctx[s:s + 4].float(), opts.sample_steps, opts.cfg_scale, 0, "euler",
                                             desc[s:s + 4] if model.texture_needs_descriptor else None)
        out.append(model.decode_texture(z))
    return torch.cat(out)


def train_flow(model, train_ds, val_ds, template, opts: TextureTrainOptions) -> dict:
    """Phase 3 -> {"steps", "best_step", "best_val_l1", "curve", "seconds"}."""
    from animallift.model import save_checkpoint

    tr_c = context_cache(model, train_ds, "train", opts)
    va_c = context_cache(model, val_ds, "val", opts)
    tr_z, va_z = latent_cache(model, train_ds, "train", opts), latent_cache(model, val_ds, "val", opts)
    uv_tex = _uv_mask(template, model.cfg.autoencoder.resolution)
    k = min(opts.val_textures, len(val_ds))
    val_gt = _textures(val_ds, range(k))
    model.set_phase("joint")
    for p in model.parameters():
        p.requires_grad_(False)
    for p in model.flow.parameters():
        p.requires_grad_(True)
    ph = _Phase(opts.out, "flow", model, list(model.flow.parameters()), opts.lr, opts.flow_steps, opts, template)
    ph.resume()
    best_file = opts.out / "best" / "selection.json"
    best = read_json(best_file, "selection") if best_file.is_file() else {"step": None, "val_l1": float("inf")}
    n, t0 = tr_z.shape[0], time.time()

    def validate() -> dict:
        model.eval()
        g = torch.Generator().manual_seed(12345)
        losses = []
        with torch.no_grad():
            for s in range(0, va_z.shape[0], opts.batch_size):
                sl = slice(s, s + opts.batch_size)
                losses.append(float(model.texture_flow_loss(va_c["context"][sl].float(), va_z[sl], uv_tex,
                                                            va_c["descriptor"][sl], g)))
            tex = sample_textures(model, va_c["context"][:k], va_c["descriptor"][:k], opts)
        return {"val/flow": float(np.mean(losses)), "val/uv_l1": masked_l1(tex, val_gt, uv_tex), "textures": tex}

    if ph.step == 0 and best["step"] is None:
        v = validate()
        ph.log.append({"step": 0, "phase": "flow", "val/flow": v["val/flow"], "val/uv_l1": v["val/uv_l1"]})
        _say(opts, f"flow step 0: val flow {v['val/flow']:.4f}, val UV L1 {v['val/uv_l1']:.4f}")
    while ph.step < opts.flow_steps:
        rows = torch.from_numpy(np.random.default_rng([opts.seed, 7, ph.step]).integers(0, n, opts.batch_size))
        model.train()
        loss = model.texture_flow_loss(tr_c["context"][rows].float(), tr_z[rows], uv_tex, tr_c["descriptor"][rows],
                                       ph.generator)
        ph.update(loss)
        row = {"step": ph.step, "phase": "flow", "train/flow": loss.item(), "lr": ph.lr_at(ph.step - 1)}
        if ph.step % opts.val_every == 0 or ph.step == opts.flow_steps:
            v = validate()
            row.update({"val/flow": v["val/flow"], "val/uv_l1": v["val/uv_l1"]})
            ph.checkpoint({"val_uv_l1": v["val/uv_l1"]})
            if v["val/uv_l1"] < best["val_l1"]:
                best = {"step": ph.step, "val_l1": v["val/uv_l1"]}
                save_checkpoint(opts.out / "best", model, extra={"step": ph.step, "phase": "flow",
                                                                 "val_uv_l1": v["val/uv_l1"]})
                atomic_write_json(best_file, best)
                write_val_sheet(opts.out / "flow" / "val_sheet.png", val_gt[:6], v["textures"][:6],
                                f"step {ph.step}: val UV L1 {v['val/uv_l1']:.4f}")
            ph.log.write_csv()
            ph.log.plot()
            _say(opts, f"flow step {ph.step}/{opts.flow_steps}: train {loss.item():.4f}, val flow "
                       f"{v['val/flow']:.4f}, val UV L1 {v['val/uv_l1']:.4f} (best {best['val_l1']:.4f} at "
                       f"{best['step']}; {time.time() - t0:.0f} s)")
        ph.log.append(row)
    curve = [{"step": r["step"], "val_uv_l1": r["val/uv_l1"]} for r in ph.log.rows if "val/uv_l1" in r]
    return {"steps": ph.step, "best_step": best["step"], "best_val_l1": best["val_l1"], "curve": curve,
            "seconds": round(time.time() - t0, 1)}


def write_val_sheet(path: Path, gt: torch.Tensor, pred: torch.Tensor, title: str) -> None:
    """Two rows: GT textures over the sampled ones (downsized to 256²)."""
    import torch.nn.functional as F

    from animallift.imaging import write_png

    small = lambda x: F.interpolate(x, size=256, mode="area")  # noqa: E731
    top = torch.cat(list(small(gt)), dim=2)
    bottom = torch.cat(list(small(pred.clamp(0, 1))), dim=2)
    img = torch.cat([top, bottom], dim=1).permute(1, 2, 0).numpy()
    path.parent.mkdir(parents=True, exist_ok=True)
    write_png(path, np.clip(np.rint(img * 255), 0, 255).astype(np.uint8))
    (path.with_suffix(".txt")).write_text(title + "\nrow 1: GT textures; row 2: sampled from the photo's render\n")


# ------------------------------------------------------------------------------------------------ the command
def _split(data: Path, split: str, template, limit: int | None):
    from animallift.train.dataset import AnimalDataset

    ds = AnimalDataset(data, split, template=template)
    if limit is not None and limit < len(ds):
        ds.records = ds.records[:limit]
    return ds


def train_texture(opts: TextureTrainOptions, template=None) -> dict:
    """Run the phases in order (each skipped when its result exists) -> summary dict (also RUN/summary.json)."""
    from animallift.canon.template import load_template
    from animallift.model import load_checkpoint
    from animallift.train.checkpoints import latest_checkpoint, publish_final

    bad = [p for p in opts.phases if p not in PHASES]
    if bad:
        raise InputError(f"unknown phase(s) {', '.join(bad)}; use some of {', '.join(PHASES)}")
    if opts.threads:
        torch.set_num_threads(int(opts.threads))
    torch.manual_seed(opts.seed)
    template = template or load_template()
    model = build_texture_model(opts.init, opts.config, template)
    train_ds = _split(opts.data, "train", template, opts.train_limit)
    val_ds = _split(opts.data, "val", template, opts.val_limit)
    if "flow" in opts.phases and "ae" not in opts.phases and latest_checkpoint(opts.out / "ae") is None:
        raise InputError(f"{opts.out}/ae has no AE checkpoint; run the ae phase first (--phases ae)")
    claim_folder(opts.out, "pipeline train-texture", legacy=("ae/latest.json",))  # once the inputs are good
    summary_path = opts.out / "summary.json"
    summary = read_json(summary_path, "summary") if summary_path.is_file() else {}
    summary["options"] = {k: (str(v) if isinstance(v, Path) else v) for k, v in dataclasses.asdict(opts).items()}
    summary["samples"] = {"train": len(train_ds), "val": len(val_ds)}
    if "ae" in opts.phases:
        done = train_ae(model, train_ds, val_ds, template, opts)
        if done["val_psnr"] is not None or "ae" not in summary:  # None: it was finished before this call
            summary["ae"] = done
    else:  # the AE of a finished (or running) phase 1
        latest = latest_checkpoint(opts.out / "ae")
        if latest is not None:
            model.ae.load_state_dict(load_checkpoint(latest, template).ae.state_dict())
    if "context" in opts.phases:
        t0 = time.time()
        for ds, split in ((train_ds, "train"), (val_ds, "val")):
            context_cache(model, ds, split, opts)
        summary["context_seconds"] = round(time.time() - t0, 1)
    if "flow" in opts.phases:
        summary["flow"] = train_flow(model, train_ds, val_ds, template, opts)
        publish_final(opts.out, opts.out / "best")
    atomic_write_json(summary_path, summary)
    return summary
