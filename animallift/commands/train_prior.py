"""``pipeline train-prior --data DIR [--data DIR ...] --out RUN/ [--steps N]``: the prior-first geometry head."""
from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("train-prior", help="train the prior-first geometry head on renders read by the pipeline",
                       description="Run each render through the pipeline's recognize and encode stages, cache "
                                   "the geometry stage's prior inputs, and train the prior-first head "
                                   "(model/prior_geometry.py; geometry shape_prior: learned). RUN/final holds "
                                   "the head at its lowest validation loss; copy it to the folder that "
                                   "geometry.prior_head names.")
    p.add_argument("--data", required=True, type=Path, action="append",
                   help="dataset folder written by `pipeline datagen` (repeatable; train and val splits used)")
    p.add_argument("--out", required=True, type=Path, help="run folder (feature cache, logs, final/)")
    p.add_argument("--pipeline", type=Path, default=None, help="pipeline file that makes the features")
    p.add_argument("--train-limit", type=int, default=None, help="first N training samples of each dataset")
    p.add_argument("--val-limit", type=int, default=None, help="first N validation samples of each dataset")
    p.add_argument("--steps", type=int, default=3000, help="optimiser steps (default 3000)")
    p.add_argument("--batch-size", type=int, default=64, help="batch size (default 64)")
    p.add_argument("--lr", type=float, default=1e-3, help="peak learning rate, warm-up then cosine decay (default 1e-3)")
    p.add_argument("--seed", type=int, default=0, help="seed of the batches and prior replacement (default 0)")
    p.add_argument("--no-feature", action="store_true",
                   help="the head reads the readings only, not the v1 geometry head's pooled image feature (on "
                        "real photos that feature is off the renders' distribution; MODEL.md)")
    p.add_argument("--recognizer-only", action="store_true",
                   help="the head reads the recognizer's reading alone: neither the v1 head's pooled feature nor "
                        "its species and shape (implies --no-feature)")
    p.add_argument("--gt-prior-share", type=float, default=0.3,
                   help="share of training rows whose reading becomes a sure one of the right animal (default 0.3)")
    p.add_argument("--wrong-prior-share", type=float, default=0.1,
                   help="share of training rows whose reading becomes a sure one of a wrong animal (default 0.1)")
    p.add_argument("--features-only", action="store_true", help="build the feature cache and stop")
    p.add_argument("--no-progress", action="store_true", help="no progress output")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from animallift.errors import InputError
    from animallift.train.prior_geometry import PriorTrainOptions, extract_features, feature_file, train_prior

    for name in ("train_limit", "val_limit", "steps", "batch_size"):
        v = getattr(args, name)
        if v is not None and v < 1:
            raise InputError(f"--{name.replace('_', '-')} must be at least 1, got {v}")
    shares = (args.gt_prior_share, args.wrong_prior_share)
    if min(shares) < 0.0 or sum(shares) > 1.0:
        raise InputError(f"--gt-prior-share and --wrong-prior-share must be at least 0 and sum to at most 1, got "
                         f"{shares[0]} and {shares[1]}")
    opts = PriorTrainOptions(data=list(args.data), out=args.out, pipeline=args.pipeline,
                             train_limit=args.train_limit, val_limit=args.val_limit, steps=args.steps,
                             batch_size=args.batch_size, lr=args.lr, seed=args.seed,
                             use_feature=not (args.no_feature or args.recognizer_only),
                             use_head=not args.recognizer_only, gt_prior_share=args.gt_prior_share,
                             wrong_prior_share=args.wrong_prior_share, progress=not args.no_progress)
    if args.features_only:
        from animallift.evaluate.data import EvalDataset

        for d in opts.data:
            for split, limit in (("train", opts.train_limit), ("val", opts.val_limit)):
                if not EvalDataset(d).sample_ids(split):
                    continue
                rows = extract_features(d, split, feature_file(opts.out, d, split), opts.pipeline, limit,
                                        opts.progress)
                print(f"{d}/{split}: {len(rows['target'])} rows in {feature_file(opts.out, d, split)}")
        return 0
    s = train_prior(opts)
    print(f"trained the prior-first head on {s['train_rows']} rows ({s['learned_keys']} keys learned) in "
          f"{s['total_s']} s; best val vertex L1 {s['best_val_vertex_l1']:.5f} at step {s['best_step']}; "
          f"final {args.out / 'final'}")
    return 0
