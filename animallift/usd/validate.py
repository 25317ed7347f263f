"""Check a written asset: every pxr.UsdValidation validator, plus UsdSkel sanity (usd-dcc.md §7).

usd-core 26.x ships the validation framework (`UsdValidation`) but neither `usdchecker` nor
`UsdUtils.ComplianceChecker`, so this is the CI-friendly checker.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from pxr import Usd, UsdSkel, UsdValidation


def validation_problems(stage: Usd.Stage) -> list[str]:
    """Every error/warning of all registered UsdValidation validators, as "validator | message" strings."""
    validators = UsdValidation.ValidationRegistry().GetOrLoadAllValidators()
    errors = UsdValidation.ValidationContext(validators).Validate(stage)
    return [f"{e.GetValidator().GetMetadata().name} | {e.GetMessage()}" for e in errors if not e.HasNoError()]


def skel_problems(stage: Usd.Stage, *, expect_joints: int | None = None,
                  expect_targets: tuple[str, ...] = ()) -> list[str]:
    """UsdSkel checks the validators do not make: the default prim is a SkelRoot whose skeleton resolves,
    every skinning target has per-point influences with indices in range and weights summing to 1, and each
    prim named in ``expect_targets`` (prim names, e.g. "Body", "Fur") is a skinning target."""
    problems: list[str] = []
    root = stage.GetDefaultPrim()
    if not root or not root.IsA(UsdSkel.Root):
        return [f"default prim {root.GetPath() if root else None} is not a SkelRoot"]
    cache = UsdSkel.Cache()
    cache.Populate(UsdSkel.Root(root), Usd.TraverseInstanceProxies())
    bindings = cache.ComputeSkelBindings(UsdSkel.Root(root), Usd.TraverseInstanceProxies())
    if not bindings:
        return ["no skeleton binding under the SkelRoot"]
    targets: set[str] = set()
    for binding in bindings:
        skel_query = cache.GetSkelQuery(binding.GetSkeleton())
        n_joints = len(skel_query.GetJointOrder())
        if expect_joints is not None and n_joints != expect_joints:
            problems.append(f"skeleton {binding.GetSkeleton().GetPath()} has {n_joints} joints, expected {expect_joints}")
        if skel_query.ComputeJointLocalTransforms(Usd.TimeCode.Default()) is None:
            problems.append(f"skeleton {binding.GetSkeleton().GetPath()}: local transforms do not compute")
        for query in binding.GetSkinningTargets():
            prim = query.GetPrim()
            targets.add(prim.GetName())
            problems += _influence_problems(prim, query, n_joints)
    problems += [f"{name} is not a skinning target" for name in expect_targets if name not in targets]
    return problems


def _influence_problems(prim: Usd.Prim, query: UsdSkel.SkinningQuery, n_joints: int) -> list[str]:
    name = prim.GetPath()
    if not query.HasJointInfluences():
        return [f"{name}: no joint influences"]
    k = query.GetNumInfluencesPerComponent()
    indices = np.asarray(query.GetJointIndicesPrimvar().Get())
    weights = np.asarray(query.GetJointWeightsPrimvar().Get())
    n_points = len(prim.GetAttribute("points").Get() or [])
    out = []
    if indices.size != n_points * k or weights.size != n_points * k:
        out.append(f"{name}: {indices.size} joint indices / {weights.size} weights for {n_points} points × {k}")
        return out
    if indices.size and (indices.min() < 0 or indices.max() >= n_joints):
        out.append(f"{name}: joint indices outside [0, {n_joints})")
    sums = weights.reshape(-1, k).sum(axis=1)
    if weights.size and (weights.min() < 0 or np.abs(sums - 1).max() > 1e-3):
        out.append(f"{name}: joint weights negative or rows not summing to 1 (max |sum-1| {np.abs(sums - 1).max():.3g})")
    return out


def validate_asset(path: str | Path, *, expect_joints: int | None = 35,
                   expect_targets: tuple[str, ...] = ("Body",)) -> list[str]:
    """Open ``path`` (.usdc/.usda/.usdz) and return every problem found; an empty list means clean."""
    stage = Usd.Stage.Open(str(path))
    if stage is None:
        return [f"{path}: USD cannot open it"]
    return validation_problems(stage) + skel_problems(stage, expect_joints=expect_joints, expect_targets=expect_targets)
