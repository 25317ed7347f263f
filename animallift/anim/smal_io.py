"""Read SMAL pose sequences from disk (docs/smal_poses.md has the conventions and converters).

Accepted: an ``.npz`` with ``poses`` — float [T,35,3] axis-angle (radians, row 0 the root's global orientation,
rows 1..34 relative to the parent, SMAL joint order), or [35,3] for one pose, flat [T,105] / [105], or rotation
matrices [T,35,3,3] / [35,3,3] — and optionally ``trans`` float [T,3] (or [3]) metres. The frame is SMAL's native one, which is our
canonical frame: +X forward (tail → head), +Y the animal's left, +Z up.
"""
from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np

from animallift.canon.skeleton import NUM_JOINTS
from animallift.errors import InputError


class PoseFileError(InputError):
    """A SMAL pose file that cannot be used as it is."""


_FIX = "see docs/smal_poses.md for the expected layout"


def _rotmats_to_axis_angle(m: np.ndarray, path: Path) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    flat = m.reshape(-1, 3, 3)
    det = np.linalg.det(flat)
    ortho = np.abs(np.einsum("nij,nkj->nik", flat, flat) - np.eye(3)).max(axis=(1, 2))
    if np.any(det < 0.9) or np.any(ortho > 1e-2):
        raise PoseFileError(f"{path}: 'poses' [..., 35, 3, 3] are not rotation matrices (det {det.min():.3f}, "
                            f"|RRᵀ−I| up to {ortho.max():.3g}); {_FIX}")
    return Rotation.from_matrix(flat).as_rotvec().reshape(m.shape[:-2] + (3,))


def load_smal_poses(path: str | Path) -> tuple[np.ndarray, np.ndarray | None]:
    """Read ``path`` → (pose float32 [T,35,3] axis-angle, trans float32 [T,3] or None); PoseFileError otherwise."""
    path = Path(path)
    if not path.is_file():
        raise PoseFileError(f"pose file '{path}' does not exist; check the path given to --smal")
    if path.suffix.lower() != ".npz":
        raise PoseFileError(f"pose file '{path}' must be an .npz (np.savez(f, poses=..., trans=...)); {_FIX}")
    if not zipfile.is_zipfile(path):
        raise PoseFileError(f"{path}: not a readable .npz (not a zip archive); {_FIX}")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except ValueError as exc:
        if "pickle" in str(exc).lower():
            raise PoseFileError(f"{path}: holds Python objects (pickled); save plain float arrays with np.savez") from None
        raise PoseFileError(f"{path}: not a readable .npz ({exc}); {_FIX}") from None
    except (OSError, zipfile.BadZipFile, EOFError) as exc:
        raise PoseFileError(f"{path}: not a readable .npz ({type(exc).__name__}); {_FIX}") from None
    if "poses" not in arrays:
        alt = [k for k in ("pose", "theta", "body_pose", "global_orient") if k in arrays]
        hint = f" (found {', '.join(alt)}: rename or combine into 'poses')" if alt else ""
        raise PoseFileError(f"{path}: no 'poses' array{hint}; keys are {sorted(arrays) or 'none'}; {_FIX}")
    poses = np.asarray(arrays["poses"])
    if not np.issubdtype(poses.dtype, np.number):
        raise PoseFileError(f"{path}: 'poses' has dtype {poses.dtype}, expected float; {_FIX}")
    poses = poses.astype(np.float64)
    if poses.shape[-2:] == (3, 3) and poses.ndim in (3, 4) and poses.shape[-3] == NUM_JOINTS:
        poses = _rotmats_to_axis_angle(poses, path)
    if poses.shape[-1] == NUM_JOINTS * 3 and poses.ndim in (1, 2):   # flat SMAL theta: 105 per frame
        poses = poses.reshape(-1, NUM_JOINTS, 3)
    if poses.ndim == 2:
        poses = poses[None]
    if poses.ndim != 3 or poses.shape[1:] != (NUM_JOINTS, 3):
        raise PoseFileError(f"{path}: 'poses' has shape {tuple(arrays['poses'].shape)}, expected [T,35,3] or [35,3] "
                            f"axis-angle (or [T,35,3,3] matrices) in SMAL joint order; {_FIX}")
    if len(poses) == 0:
        raise PoseFileError(f"{path}: 'poses' holds no frames; {_FIX}")
    if not np.isfinite(poses).all():
        raise PoseFileError(f"{path}: 'poses' has NaN or infinite values (first at frame "
                            f"{int(np.argwhere(~np.isfinite(poses))[0, 0])}); fix the file")
    if np.abs(poses).max() > 4 * np.pi:
        raise PoseFileError(f"{path}: 'poses' has |angle| up to {np.abs(poses).max():.1f}; expected radians "
                            f"(convert degrees with np.deg2rad)")
    trans = None
    if "trans" in arrays:
        trans = np.asarray(arrays["trans"], dtype=np.float64)
        if trans.shape == (3,):
            trans = np.broadcast_to(trans, (len(poses), 3)).copy()
        if trans.shape != (len(poses), 3):
            raise PoseFileError(f"{path}: 'trans' has shape {trans.shape}, expected [{len(poses)}, 3] "
                                f"(one translation in metres per pose); {_FIX}")
        if not np.isfinite(trans).all():
            raise PoseFileError(f"{path}: 'trans' has NaN or infinite values; fix the file")
    return poses.astype(np.float32), (None if trans is None else trans.astype(np.float32))
