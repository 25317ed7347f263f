"""Deterministic npz bytes: the one writer behind the pipeline's cache entries and the dataset builder's files.

``np.savez`` stamps the current time into every zip entry, which would break same-seed → same-bytes; here the
entries are sorted by name, stored uncompressed and dated 1980-01-01. No pickle (object arrays are refused).
(Not in :mod:`animallift.atomic`: the committed breed and coat tables carry a digest of that file's bytes.)
"""
from __future__ import annotations

import io
import zipfile
from collections.abc import Mapping

import numpy as np


def npz_bytes(arrays: Mapping[str, np.ndarray]) -> bytes:
    """An ``.npz`` of ``arrays`` whose bytes depend only on the arrays (read back with ``allow_pickle=False``)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_STORED) as zf:
        for name in sorted(arrays):
            arr = np.ascontiguousarray(arrays[name])
            if arr.dtype == object:
                raise TypeError(f"{name}: object arrays cannot be stored without pickle")
            entry = io.BytesIO()
            np.lib.format.write_array(entry, arr, allow_pickle=False)
            zf.writestr(zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0)), entry.getvalue())
    return buf.getvalue()
