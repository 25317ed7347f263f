"""Atomic writes for canonical-template outputs: the shared helpers of animallift/atomic.py."""
from animallift.atomic import atomic_savefig, atomic_write_bytes

__all__ = ["atomic_savefig", "atomic_write_bytes"]
