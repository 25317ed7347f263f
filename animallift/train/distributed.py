"""Multi-GPU data parallelism via torchrun: DDP when CUDA and WORLD_SIZE > 1, a no-op otherwise.

``torchrun --nproc_per_node G -m animallift.cli train ...`` (or ``torchrun --nproc_per_node G $(which
pipeline) train ...``) sets RANK / WORLD_SIZE / LOCAL_RANK; each rank reads its own slice of the sample stream
(see stream.py), rank 0 alone logs, validates and writes checkpoints.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

import torch
from torch import nn


@dataclass(frozen=True)
class DistInfo:
    rank: int = 0
    world_size: int = 1
    local_rank: int = 0
    device: torch.device = torch.device("cpu")

    @property
    def is_main(self) -> bool:
        return self.rank == 0

    @property
    def enabled(self) -> bool:
        return self.world_size > 1


def setup(device: str | None = None) -> DistInfo:
    """Join the torchrun process group when WORLD_SIZE > 1 and CUDA exists; otherwise single process on
    ``device`` (default: cuda if available, else cpu)."""
    world = int(os.environ.get("WORLD_SIZE", "1"))
    if world > 1 and torch.cuda.is_available():
        import torch.distributed as dist

        local = int(os.environ.get("LOCAL_RANK", "0"))
        torch.cuda.set_device(local)
        if not dist.is_initialized():
            dist.init_process_group("nccl")
        return DistInfo(dist.get_rank(), dist.get_world_size(), local, torch.device("cuda", local))
    dev = torch.device(device) if device else torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return DistInfo(device=dev)


def teardown(info: DistInfo) -> None:
    if info.enabled:
        import torch.distributed as dist

        if dist.is_initialized():
            dist.destroy_process_group()


class LossModule(nn.Module):
    """``forward(batch, phase, generator) = model.losses(...)``: DDP only syncs gradients of ``forward``."""

    def __init__(self, model: nn.Module):
        super().__init__()
        self.model = model

    def forward(self, batch: dict, phase: str, generator=None):
        return self.model.losses(batch, phase, generator=generator)


def wrap(model: nn.Module, info: DistInfo) -> nn.Module:
    """LossModule(model), inside DDP when distributed (unused parameters allowed: each phase trains a subset)."""
    module = LossModule(model)
    if info.enabled:
        from torch.nn.parallel import DistributedDataParallel

        return DistributedDataParallel(module, device_ids=[info.local_rank], find_unused_parameters=True)
    return module


def barrier(info: DistInfo) -> None:
    if info.enabled:
        import torch.distributed as dist

        dist.barrier()
