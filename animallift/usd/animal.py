"""The animal asset in memory: the one typed owner of what an AnimalLift USD asset holds.

``pipeline run``'s usd_export stage builds it from the predicted stages (:meth:`AnimalAsset.from_prediction`),
``read_asset`` rebuilds it from a layer, and the derived-asset commands (animate, pose, edit, blend) change and
write it; :func:`animallift.usd.asset.write_asset` is the one writer under :meth:`AnimalAsset.write`.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from animallift.fur.strand_rebuild import SkinnedStrands
    from animallift.parts import Geometry, Texture

# Joints per strand root when a derived asset is written. A root skinned as a point with its face's blended
# weights cannot follow the linear triangle exactly (the blend is bilinear); keeping every joint of the blend
# (≤ 12, in practice ≤ 6 on the template) leaves only that second-order term: 12 random SMAL poses (σ = 0.3 rad
# on every joint) gave a 99th-percentile root-to-surface distance of 2.3 mm with 4 influences, 0.73 mm with 6–12.
ROOT_SKIN_INFLUENCES = 8


@dataclass(frozen=True)
class AnimalAsset:
    """An asset in memory, in :func:`write_asset`'s vocabulary.

    vertices float32 [N,3], normals float32 [N,3] (None: computed when written), faces int64 [F,3], uv float32 [U,2], uv_faces int64 [F,3];
    joints float32 [J,3] rest joint positions; joint_names / parents per joint; skin_indices int [N,K],
    skin_weights float32 [N,K]; texture float32 [H,W,3] sRGB-encoded albedo read from ``texture_path`` (None
    once edited: the array is written instead of copying the file);
    strands: :class:`~animallift.fur.strand_rebuild.Strands` (``cell`` is −1: USD does not keep the fur grid)
    or None; root_skin (indices int32 [M,K], weights float32 [M,K]) per strand or None; clips: the
    SkelAnimations as :class:`~animallift.anim.clips.Clip` (the bound one first); custom_data: the SkelRoot's
    ``animallift:*`` customData without the prefix; up_axis of the layer.
    """

    vertices: np.ndarray
    normals: np.ndarray | None
    faces: np.ndarray
    uv: np.ndarray
    uv_faces: np.ndarray
    joints: np.ndarray
    joint_names: tuple[str, ...]
    parents: tuple[int, ...]
    skin_indices: np.ndarray
    skin_weights: np.ndarray
    texture: np.ndarray
    texture_path: Path | None
    strands: object | None
    root_skin: tuple[np.ndarray, np.ndarray] | None
    clips: tuple = ()
    custom_data: dict = field(default_factory=dict)
    up_axis: str = "Y"

    @classmethod
    def from_prediction(cls, template, *, geometry: Geometry, texture: Texture, strands: SkinnedStrands | None,
                        custom_data: dict, up_axis: str = "Y") -> "AnimalAsset":
        """The asset of a prediction on the canonical ``template`` (its topology, UV layout, rig and skin
        weights) from the stages' typed parts: the geometry stage's mesh, the texture stage's sRGB texture, the
        strand_rebuild stage's strands with their per-strand root skin, and the recognizer's summary."""
        from animallift.canon.skeleton import JOINT_NAMES, PARENTS

        return cls(vertices=geometry.vertices, normals=None, faces=template.faces, uv=template.uv,
                   uv_faces=template.uv_faces, joints=geometry.joints, joint_names=tuple(JOINT_NAMES),
                   parents=tuple(PARENTS), skin_indices=template.skin_indices, skin_weights=template.skin_weights,
                   texture=texture.rgb, texture_path=None, strands=None if strands is None else strands.strands,
                   root_skin=None if strands is None else strands.root_skin, custom_data=dict(custom_data),
                   up_axis=up_axis)

    def replace(self, **changes) -> "AnimalAsset":
        return dataclasses.replace(self, **changes)

    def with_root_skin(self, k: int = ROOT_SKIN_INFLUENCES) -> "AnimalAsset":
        """Recompute the strands' rigid root skinning from (face, bary) with ``k`` joints per root."""
        if self.strands is None:
            return self
        from animallift.fur.strand_rebuild import root_skin_weights

        skin = root_skin_weights(self.strands.face, self.strands.bary, self.faces, self.skin_indices,
                                 self.skin_weights, k=k, num_joints=len(self.joints))
        return self.replace(root_skin=skin)

    @property
    def species(self) -> str:
        return str(self.custom_data.get("species", "dog"))

    def write(self, path: str | Path, *, texture=None, clips=None):
        """Write this asset with :func:`write_asset` (texture: the file when unchanged, else the array)."""
        from animallift.usd.asset import write_asset

        if texture is None:
            texture = self.texture_path if self.texture_path is not None else self.texture
        return write_asset(path, vertices=self.vertices, faces=self.faces, uv=self.uv, uv_faces=self.uv_faces,
                           joints=self.joints, skin_indices=self.skin_indices, skin_weights=self.skin_weights,
                           texture=texture, normals=self.normals,
                           parents=self.parents, joint_names=self.joint_names, strands=self.strands,
                           root_skin=self.root_skin, up_axis=self.up_axis, custom_data=self.custom_data,
                           clips=self.clips if clips is None else clips,
                           fps=(self.clips[0].fps if self.clips else 24.0))


# ---------------------------------------------------------------- photo_fit
PHOTO_CLIP = "photo"
"""the clip (``clip`` variant set) holding the pose fitted to the photo"""


def photo_clip(pose: np.ndarray, trans: np.ndarray, fps: float = 24.0):
    """The photo_fit stage's pose (SMAL axis-angle [35,3], root translation [3], canonical) as a one-frame
    :class:`~animallift.anim.clips.Clip` named :data:`PHOTO_CLIP`."""
    from animallift.anim.clips import Clip

    return Clip(name=PHOTO_CLIP, pose=np.asarray(pose, np.float32)[None], trans=np.asarray(trans, np.float32)[None],
                fps=float(fps), loop=False, source="photo_fit")
