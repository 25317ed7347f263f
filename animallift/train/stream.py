"""An endless, seeded stream of training samples whose position alone fixes what comes next.

Position p of the stream is sample ``perm_e[p mod n]`` of epoch e = p // n, with ``perm_e`` a permutation drawn
from (seed, e), augmented with a seed drawn from (seed, p). Micro-batch m of rank r (of W ranks, batch B) holds
positions (m·W + r)·B … (m·W + r)·B + B − 1. So a run resumed at step k restarts the stream at micro-batch
k·accum and sees exactly the samples and augmentations of an uninterrupted run, with any number of loader
workers; nothing of the data loader needs saving.
"""
from __future__ import annotations

import functools

import numpy as np
from torch.utils.data import DataLoader, Dataset, Sampler


class SampleStream(Dataset):
    """Map-style view: ``stream[p]`` -> ``dataset.load(index, aug_seed)`` (aug_seed None when not augmenting)."""

    def __init__(self, dataset, seed: int, augment: bool):
        self.dataset = dataset
        self.seed = int(seed)
        self.augment = augment
        self.n = len(dataset)

    def __len__(self) -> int:  # only informative: positions are unbounded
        return self.n

    @functools.lru_cache(maxsize=4)
    def _perm(self, epoch: int) -> np.ndarray:
        return np.random.default_rng([self.seed, 0x5EED, epoch]).permutation(self.n)

    def locate(self, position: int) -> tuple[int, int]:
        """Position -> (dataset index, augmentation seed)."""
        epoch, offset = divmod(int(position), self.n)
        aug_seed = int(np.random.default_rng([self.seed, 0xA06, int(position)]).integers(0, 2**62))
        return int(self._perm(epoch)[offset]), aug_seed

    def __getitem__(self, position: int) -> dict:
        index, aug_seed = self.locate(position)
        return self.dataset.load(index, aug_seed if self.augment else None)


class PositionSampler(Sampler):
    """Stream positions of micro-batches [start, stop) for one rank (flat, in batch order)."""

    def __init__(self, start: int, stop: int, batch_size: int, rank: int = 0, world_size: int = 1):
        self.start, self.stop = int(start), int(stop)
        self.batch_size, self.rank, self.world_size = int(batch_size), int(rank), int(world_size)

    def __iter__(self):
        for m in range(self.start, self.stop):
            first = (m * self.world_size + self.rank) * self.batch_size
            yield from range(first, first + self.batch_size)

    def __len__(self) -> int:
        return max(0, self.stop - self.start) * self.batch_size


def stream_loader(stream: SampleStream, start: int, stop: int, batch_size: int, num_workers: int = 0,
                  rank: int = 0, world_size: int = 1, pin_memory: bool = False) -> DataLoader:
    """DataLoader over micro-batches [start, stop) of ``stream``; every batch has exactly ``batch_size`` items."""
    sampler = PositionSampler(start, stop, batch_size, rank, world_size)
    return DataLoader(stream, batch_size=batch_size, sampler=sampler, num_workers=num_workers,
                      pin_memory=pin_memory, persistent_workers=False, drop_last=False)
