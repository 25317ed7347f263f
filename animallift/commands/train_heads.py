"""``pipeline train-heads --init CKPT --data DIR --out RUN/ [--config CFG] [--steps N] [--views K]``."""
from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    from animallift.devices import device_arg

    p = sub.add_parser("train-heads", help="phase 3: train the geometry and fur heads on cached frozen-encoder tokens",
                       description="Freeze the encoder of a `pipeline train` checkpoint, encode every training "
                                   "sample once per augmented view, and train the geometry and fur heads on the "
                                   "cached tokens (MODEL.md). RUN/final holds each head at its lowest val loss.")
    p.add_argument("--init", required=True, type=Path, help="checkpoint folder to start from (e.g. RUN/final)")
    p.add_argument("--data", required=True, type=Path, help="dataset folder written by `pipeline datagen`")
    p.add_argument("--out", required=True, type=Path, help="new run folder (token cache, logs, final/)")
    p.add_argument("--config", type=Path, default=None,
                   help="architecture of the result (default: the --init checkpoint's); heads whose shapes "
                        "change start fresh")
    p.add_argument("--steps", type=int, default=4000, help="optimiser steps (default 4000)")
    p.add_argument("--batch-size", type=int, default=32, help="batch size (default 32)")
    p.add_argument("--lr", type=float, default=3e-4, help="peak learning rate, cosine decay (default 3e-4)")
    p.add_argument("--views", type=int, default=4, help="augmented views per training sample (default 4)")
    p.add_argument("--val-every", type=int, default=250, help="validation interval in steps (default 250)")
    p.add_argument("--heads", default="geometry,fur", help="heads to train, comma list (default geometry,fur); "
                                                            "the others keep the --init weights")
    p.add_argument("--select", action="append", default=[], metavar="HEAD=LOSS",
                   help="val loss that picks a head's step (default geometry=mesh, fur=fur; e.g. geometry=shape)")
    p.add_argument("--seed", type=int, default=0, help="seed of the views and the batch order (default 0)")
    p.add_argument("--device", default=None, type=device_arg, help="cpu | cuda (default: cuda if available)")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from animallift.errors import InputError
    from animallift.train.heads import HeadTrainOptions, train_heads

    select = {}
    for item in args.select:
        head, sep, loss = item.partition("=")
        if not sep or not head or not loss:
            raise InputError(f"--select {item!r} is not HEAD=LOSS (e.g. --select geometry=shape)")
        select[head.strip()] = loss.strip()
    heads = tuple(h.strip() for h in args.heads.split(",") if h.strip())
    s = train_heads(HeadTrainOptions(init=args.init, data=args.data, out=args.out, config=args.config,
                                     steps=args.steps, batch_size=args.batch_size, lr=args.lr, views=args.views,
                                     heads=heads, select=select, val_every=args.val_every, seed=args.seed,
                                     device=args.device, progress=not args.no_progress))
    best = s["best_val"]
    steps = ", ".join(f"{k} {v}" for k, v in s["selected_steps"].items())
    print(f"trained the heads for {args.steps} steps in {s['train_seconds']} s (+{s['prep_seconds']} s caching); "
          f"selected steps {steps} (val vert {best.get('vert', float('nan')):.4g}, "
          f"fur offsets {best.get('fur_offsets', float('nan')):.4g}); final {s['final']}")
    return 0
