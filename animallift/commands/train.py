"""``pipeline train --config CFG --data DIR --out RUN/ [--resume] [--steps N] [--seed S]``."""
from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    from animallift.devices import device_arg

    p = sub.add_parser("train", help="train the networks: phase 1 texture AE, phase 2 heads jointly (AE frozen)",
                       description="Train on a `pipeline datagen` folder (or the paper's released layout). "
                                   "Multi-GPU: torchrun --nproc_per_node G $(which pipeline) train ...")
    p.add_argument("--config", required=True, type=Path, help="model/training yaml, e.g. configs/cpu.yaml")
    p.add_argument("--data", required=True, type=Path, help="dataset folder (dataset.json) or paper layout root")
    p.add_argument("--out", required=True, type=Path, help="run folder (checkpoints, logs, val sheets)")
    p.add_argument("--resume", action="store_true", help="continue the run in --out from its latest checkpoint")
    p.add_argument("--steps", type=int, default=None, help="total steps of both phases (default: the config's)")
    p.add_argument("--seed", type=int, default=None, help="replaces train.seed of the config")
    p.add_argument("--stop-after", type=int, default=None, metavar="STEP",
                   help="stop with a checkpoint after this step (a time-limited job); --resume continues")
    p.add_argument("--device", default=None, type=device_arg, help="cpu | cuda | cuda:1 (default: cuda if available)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from animallift.errors import InputError
    from animallift.train.loop import TrainOptions, train

    if args.steps is not None and args.steps <= 0:
        raise InputError(f"--steps must be positive, got {args.steps}")
    summary = train(TrainOptions(config=args.config, data=args.data, out=args.out, resume=args.resume,
                                 steps=args.steps, seed=args.seed, device=args.device,
                                 progress=not args.no_progress, stop_after=args.stop_after))
    last = summary.get("last", {})
    total = {k: v for k, v in last.items() if k.endswith("/total")}
    print(f"trained to step {summary['stopped_at']} of {summary['steps']} in {summary['seconds']} s; final {summary.get('final', '-')}; "
          + ", ".join(f"{k} {v:.4g}" for k, v in total.items()))
    return 0
