"""argparse pieces shared by the pipeline verbs (run, explain, status, graph, clean)."""
from __future__ import annotations

import argparse

from animallift.engine.spec import PipelineSpec, load_spec
from animallift.engine.store import Store, resolve_root


def add_cache_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--artifacts", metavar="DIR", help="cache root (default: $PIPELINE_ARTIFACTS or ./artifacts)")


def add_spec_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--pipeline", metavar="FILE", help="pipeline file (default: ./pipeline.yaml)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="STAGE.PARAM=VALUE",
                   help="override one param, e.g. texture_flow.cfg_scale=2.0 (repeatable)")
    add_cache_args(p)


def open_store(args) -> Store:
    return Store(resolve_root(getattr(args, "artifacts", None)))


def open_spec(args, registry=None) -> PipelineSpec:
    return load_spec(getattr(args, "pipeline", None), registry=registry, overrides=getattr(args, "overrides", ()))


def human_bytes(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return f"{n:.1f} GiB"
