"""``pipeline train-texture --init CKPT --config CFG --data DIR --out RUN/ [--phases ae,context,flow]``."""
from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("train-texture",
                       help="train the texture AE, then the coat-descriptor-conditioned texture flow on cached features",
                       description="Phase ae: a fresh texture AE on the training textures. Phase context: every "
                                   "render through the frozen encoder of --init on the pipeline's model input, "
                                   "and its coat descriptor under the exact mask. Phase flow: the AE latents are "
                                   "cached and the flow trains on (context, descriptor, latent); RUN/final holds "
                                   "the flow of the lowest val UV L1 (MODEL.md). Rerunning resumes.")
    p.add_argument("--init", required=True, type=Path, help="checkpoint whose encoder and heads are kept "
                                                            "(e.g. animallift/weights/cpu)")
    p.add_argument("--config", required=True, type=Path,
                   help="architecture of the result (e.g. configs/cpu.yaml); only its autoencoder/flow may differ")
    p.add_argument("--data", required=True, type=Path, help="dataset folder written by `pipeline datagen`")
    p.add_argument("--out", required=True, type=Path, help="run folder (checkpoints, caches, logs, final/)")
    p.add_argument("--phases", default="ae,context,flow",
                   help="comma list of phases to run (default all; context can run beside ae in a 2nd process)")
    p.add_argument("--ae-steps", type=int, default=1500, help="AE optimiser steps (default 1500)")
    p.add_argument("--flow-steps", type=int, default=3000, help="flow optimiser steps (default 3000)")
    p.add_argument("--batch-size", type=int, default=16, help="flow batch size (default 16)")
    p.add_argument("--val-every", type=int, default=250, help="flow validation interval in steps (default 250)")
    p.add_argument("--val-textures", type=int, default=24,
                   help="val samples whose sampled texture is scored at each validation (default 24)")
    p.add_argument("--train-limit", type=int, default=None, help="use only the first N training samples")
    p.add_argument("--val-limit", type=int, default=None, help="use only the first N val samples")
    p.add_argument("--seed", type=int, default=0, help="seed of crops, batches and noise (default 0)")
    p.add_argument("--threads", type=int, default=None, help="torch threads (1 when anything shares the cores)")
    p.add_argument("--no-progress", action="store_true", help="no progress lines")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from animallift.errors import InputError
    from animallift.train.texture_flow import TextureTrainOptions, train_texture

    for name in ("ae_steps", "flow_steps", "batch_size", "val_every", "val_textures"):
        if getattr(args, name) < 1:
            raise InputError(f"--{name.replace('_', '-')} must be at least 1, got {getattr(args, name)}")
    phases = tuple(p.strip() for p in args.phases.split(",") if p.strip())
    s = train_texture(TextureTrainOptions(
        init=args.init, data=args.data, out=args.out, config=args.config, phases=phases, ae_steps=args.ae_steps,
        flow_steps=args.flow_steps, batch_size=args.batch_size, val_every=args.val_every,
        val_textures=args.val_textures, train_limit=args.train_limit, val_limit=args.val_limit, seed=args.seed,
        threads=args.threads, progress=not args.no_progress))
    parts = []
    if "ae" in s:
        parts.append(f"AE {s['ae']['steps']} steps, val PSNR {s['ae'].get('val_psnr')}")
    if "flow" in s:
        parts.append(f"flow {s['flow']['steps']} steps, best val UV L1 {s['flow']['best_val_l1']:.4f} at step "
                     f"{s['flow']['best_step']}; final {args.out / 'final'}")
    if "context_seconds" in s and "context" in phases:
        parts.append(f"context of {s['samples']['train']} + {s['samples']['val']} renders cached")
    print("; ".join(parts) or "nothing to do")
    return 0
