"""Fit a species' body to real silhouettes: one shape correction shared by all its photos (issue 22).

Per photo the camera and a standing pose are free (started from :func:`animallift.fit.fitter.fit_photo` with the
pose pool restricted to ``stand``); the shape correction ``delta`` (shape-key coefficients over ``keys``) is ONE
vector for all photos of the species. The loss is the mean over photos of the per-photo fit loss of the fitter
(1 − soft IoU + chamfer + pose prior), plus

* ``figures`` × ‖W · J · delta‖² / n: J [features, keys] the morphology's feature Jacobian
  (:mod:`animallift.canon.morphology`: log ratios and log anatomy figures of the mesh, per unit of each key),
  W the fit's feature weights, figures whose source is an estimate weighted by ``estimate_weight``. A silhouette
  move that contradicts a measured figure costs; a move the figures do not see is free but for
* ``ridge`` × ‖delta‖²: keeps keys that neither silhouettes nor figures pin near the base.

The shape space is linear (vertices = mean + Σ β·D, times 1 + size, grounded), so the vertices, the regressed
joints and the grounding offset are linear in ``delta`` and the whole loss is differentiable in torch.
Deterministic (fixed initialisations, one torch thread).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from animallift.fit.fitter import FitConfig, PhotoFit

# the keys a silhouette can speak to: trunk, neck, limbs, head size (not ears, face details or the mane)
BODY_KEYS: tuple[str, ...] = (
    "head_size", "neck_length", "neck_thickness", "neck_raise", "body_length", "body_girth", "chest_width",
    "chest_depth", "belly_depth", "limb_length", "limb_thickness", "shoulder_mass", "haunch_mass", "waist",
    "leg_taper", "paw_size", "hock", "topline", "tail_thickness", "muzzle_length")


@dataclass(frozen=True)
class BaseFitConfig:
    keys: tuple[str, ...] = BODY_KEYS
    """shape keys the species correction may move"""
    steps: int = 150
    """joint Adam steps (shape, cameras, poses together)"""
    lr_shape: float = 0.03
    lr_view: float = 0.3
    """the fitter's camera and pose learning rates × this: each view starts at its own optimum, and full-size
    first Adam steps knock it off (the loss jumps before the shape has moved)"""
    figures: float = 10.0
    """weight of the figure penalty ‖W·J·delta‖² / n_features"""
    estimate_weight: float = 0.5
    """relative weight (in W) of a figure whose source is an estimate"""
    ridge: float = 0.002
    """weight of ‖delta‖² (keys in β units)"""
    interior: float = 1.5
    """pixels deeper than this inside the hard silhouette count as covered (see _soft_iou; 0: off)"""
    bound: float = 2.5
    """|delta| per key is clipped to this (β units) after every step"""
    fit: FitConfig = field(default_factory=lambda: FitConfig(poses=("stand",)))
    """the per-photo fitter's settings (its steps start each photo's camera and pose)"""


@dataclass(frozen=True)
class BaseFit:
    """The species correction: ``delta`` float64 [K] (order SHAPE_KEY_NAMES, zero outside ``keys``); the
    per-photo fits of the base (``before``) and of base + delta (``after``) with the same fitter settings;
    ``figure_change`` {feature: change of the mesh's log figure (hump: in h)} that delta causes (J · delta)."""

    delta: np.ndarray
    keys: tuple[str, ...]
    before: tuple[PhotoFit, ...]
    after: tuple[PhotoFit, ...]
    figure_change: dict
    loss: tuple[float, ...]
    """joint loss at every step"""
    joint_iou: tuple[tuple[float, ...], tuple[float, ...]] = ((), ())
    """hard IoU per photo (photo grid) after the joint optimisation with the shape frozen (control) and free"""
    joint_views: tuple[tuple, tuple] = ((), ())
    """(pose [35,3], world_to_camera [4,4] of the grounded rest-frame body) per photo at those two end states"""


def photo_mask(rgb: np.ndarray) -> np.ndarray:
    """float32 [H,W] in [0,1]: the project's animal mask of a photo (recognize's salient U²-Net-p mask)."""
    from animallift.photo.mask import MaskConfig, animal_mask

    return np.asarray(animal_mask(rgb, config=MaskConfig(method="salient")).mask, np.float32)


def fit_views(masks, template, coeffs: np.ndarray, species: str, cfg: FitConfig) -> tuple[PhotoFit, ...]:
    """fit_photo of the body ``coeffs`` [K] to each mask (camera + pose only)."""
    from animallift.fit.fitter import fit_photo

    v, j = template.shape(coeffs)
    return tuple(fit_photo(m, template, v, j, species, cfg) for m in masks)


def figure_jacobian(template, coeffs: np.ndarray, keys: tuple[str, ...], h: float = 0.1) -> np.ndarray:
    """d feature / d β [len(FEATURES), len(keys)] at ``coeffs`` (the morphology's features, central differences)."""
    from animallift.canon.morphology import _evaluator
    from animallift.canon.shape_space import SHAPE_KEY_NAMES

    ev = _evaluator(template)
    out = np.empty((len(_features()), len(keys)))
    for i, k in enumerate(keys):
        cp, cm = np.array(coeffs, np.float64), np.array(coeffs, np.float64)
        cp[SHAPE_KEY_NAMES.index(k)] += h
        cm[SHAPE_KEY_NAMES.index(k)] -= h
        out[:, i] = (ev.features(cp)[0] - ev.features(cm)[0]) / (2 * h)
    return out


def _features() -> tuple[str, ...]:
    from animallift.canon.morphology import FEATURES

    return FEATURES


def feature_weights(species: str, estimate_weight: float) -> np.ndarray:
    """W [len(FEATURES)]: the morphology's body-stage weights, estimate-sourced anatomy figures scaled down."""
    from animallift.canon.anatomy import group_figures
    from animallift.canon.morphology import _BODY_STAGE, _SPECIES_GROUP, RATIOS

    w = np.array(_BODY_STAGE[1], np.float64)
    g = group_figures(_SPECIES_GROUP[species])
    for i, name in enumerate(_features()[len(RATIOS):]):
        if "estimate" in str(g.sources.get(name, "")).lower():
            w[len(RATIOS) + i] *= estimate_weight
    return w


class _ShapeSpace:
    """Torch view of the linear shape space on the fitter's coarse mesh: (vertices, joints) of c0 + delta."""

    def __init__(self, template, c0: np.ndarray, keys: tuple[str, ...], ids: np.ndarray):
        import torch

        from animallift.canon.shape_space import SHAPE_KEY_NAMES

        c0 = np.asarray(c0, np.float64)
        dirs = template.shape_dirs.astype(np.float64)
        v_full = template.vertices.astype(np.float64) + np.tensordot(c0[:-1], dirs, axes=1)
        sel = [SHAPE_KEY_NAMES.index(k) for k in keys]
        R = template.joint_regressor.astype(np.float64)
        g = template.ground_vertices
        s = 1.0 + c0[-1]
        # everything at size c0[-1], grounded: x(delta) = s·(x0 + Σ δ_k D_k) − ground z
        self.v0 = torch.tensor(s * v_full[ids], dtype=torch.float32)
        self.dv = torch.tensor(s * dirs[sel][:, ids], dtype=torch.float32)  # [k, n, 3]
        self.j0 = torch.tensor(s * (R @ v_full), dtype=torch.float32)
        self.dj = torch.tensor(s * np.einsum("jn,knc->kjc", R, dirs[sel]), dtype=torch.float32)
        self.g0 = float(s * v_full[g, 2].mean())
        self.dg = torch.tensor(s * dirs[sel][:, g, 2].mean(axis=1), dtype=torch.float32)  # [k]

    def __call__(self, delta):
        import torch

        zero = torch.zeros(())
        lift = torch.stack([zero, zero, self.g0 + (delta * self.dg).sum()])  # grounding: soles back to z = 0
        v = self.v0 + torch.einsum("k,knc->nc", delta, self.dv) - lift
        j = self.j0 + torch.einsum("k,kjc->jc", delta, self.dj) - lift
        return v, j


def _crop_camera(fit: PhotoFit, mask: np.ndarray, cfg: FitConfig):
    """(target crop [res,res], crop intrinsics Kc, R [3,3], t [3]) of a photo fit: the fitter's working crop and
    its camera (canonical grounded body + fit.trans → camera)."""
    from animallift.fit.fitter import _crop

    m = np.asarray(mask, np.float32)
    binary = m > 0.5 * max(float(m.max()), 1e-12)
    target, ox, oy, s = _crop(binary, cfg)
    K = fit.K
    Kc = np.array([[K[0, 0] * s, 0.0, (K[0, 2] - ox) * s], [0.0, K[1, 1] * s, (K[1, 2] - oy) * s], [0, 0, 1.0]])
    M = fit.world_to_camera
    R = M[:3, :3]
    t = M[:3, 3] + R @ fit.trans.astype(np.float64)  # the camera sees the body placed at fit.trans
    return target, Kc, R, t


def fit_species_base(masks, template, c0: np.ndarray, species: str, cfg: BaseFitConfig = BaseFitConfig()
                     ) -> BaseFit:
    """The shared correction of ``c0`` [K] (a species base) to the animal ``masks`` (list of [H,W]); see the
    module docstring. Returns the before / after per-photo fits (fresh fits of the fitter, the same protocol),
    and ``joint_iou``: the hard IoU on each photo's grid after the same joint optimisation (same steps, same
    start: the before fits) with the shape frozen at the base (the control) and with the correction free."""
    from animallift.canon.shape_space import SHAPE_KEY_NAMES

    fc = cfg.fit
    c0 = np.asarray(c0, np.float64)
    before = fit_views(masks, template, c0, species, fc)
    Jf = figure_jacobian(template, c0, cfg.keys)
    W = feature_weights(species, cfg.estimate_weight)
    _, control, control_views, _ = _joint(masks, template, c0, before, cfg, W[:, None] * Jf, free=False)
    d, fitted, fitted_views, losses = _joint(masks, template, c0, before, cfg, W[:, None] * Jf, free=True)
    full = np.zeros(len(SHAPE_KEY_NAMES))
    full[[SHAPE_KEY_NAMES.index(k) for k in cfg.keys]] = d
    after = fit_views(masks, template, c0 + full, species, fc)
    change = dict(zip(_features(), (Jf @ d).round(4).tolist()))
    return BaseFit(delta=full, keys=cfg.keys, before=before, after=after, figure_change=change,
                   loss=tuple(losses), joint_iou=(control, fitted), joint_views=(control_views, fitted_views))


def _joint(masks, template, c0: np.ndarray, start: tuple[PhotoFit, ...], cfg: BaseFitConfig, WJ: np.ndarray,
           free: bool) -> tuple[np.ndarray, tuple[float, ...], tuple, list[float]]:
    """(delta over cfg.keys, hard IoU per photo on its photo grid at the end, (pose, world_to_camera) per photo
    at the end, loss per step) of the joint Adam
    fit from the ``start`` fits; ``free=False`` keeps delta at 0 (cameras and poses alone: the control)."""
    import torch

    from animallift.canon.lbs import axis_angle_to_matrix_np, lbs, lbs_np
    from animallift.fit.camera import silhouette_iou
    from animallift.fit.fitter import _Adam, _one_thread, _params, _Problem, _translation
    from animallift.synth.pose_limits import LIMITS, NOISE_STD

    fc = cfg.fit
    v_c0, j_c0 = template.shape(c0)
    WJ = torch.tensor(WJ, dtype=torch.float32)
    losses = []
    with _one_thread(), torch.inference_mode(False):
        probs, cams, poses, p0s = [], [], [], []
        for fit, m in zip(start, masks):
            target, Kc, R, t = _crop_camera(fit, m, fc)
            prob = _Problem(template, v_c0, j_c0, Kc, target, fc)
            probs.append((prob, R))
            cams.append((torch.zeros(3, requires_grad=True),
                         torch.tensor(_params(t), dtype=torch.float32, requires_grad=True)))
            poses.append(torch.tensor(fit.pose, dtype=torch.float32, requires_grad=True))
            p0s.append(torch.tensor(fit.pose, dtype=torch.float32))
        space = _ShapeSpace(template, c0, cfg.keys, probs[0][0].ids)
        delta = torch.zeros(len(cfg.keys), requires_grad=free)
        opt = _Adam(([(delta, cfg.lr_shape)] if free else [])
                    + [(p, cfg.lr_view * fc.lr_camera) for cam in cams for p in cam]
                    + [(p, cfg.lr_view * fc.lr_pose) for p in poses])
        lo = torch.from_numpy(LIMITS[..., 0].astype(np.float32))
        hi = torch.from_numpy(LIMITS[..., 1].astype(np.float32))
        std = torch.from_numpy(np.maximum(NOISE_STD, 0.05).astype(np.float32))
        sigma = fc.sigma[1]
        for _ in range(cfg.steps):
            v, j = space(delta)
            loss = 0.0
            for (prob, base_R), (rot, tpar), pose, p0 in zip(probs, cams, poses, p0s):
                pts = lbs(v, prob.w, j, pose)
                xy, z = prob.project(pts, rot, torch.from_numpy(base_R.astype(np.float32)), _translation(tpar))
                loss = loss + 1.0 - _soft_iou(prob, xy, z, sigma, cfg.interior) + fc.chamfer * prob.chamfer(xy) \
                    + fc.prior * (((pose - p0) / std) ** 2).mean()
            loss = loss / len(probs)
            if free:
                loss = loss + cfg.figures * ((WJ @ delta) ** 2).mean() + cfg.ridge * (delta ** 2).sum()
            losses.append(float(loss.detach()))
            loss.backward()
            opt.step()
            with torch.no_grad():
                delta.clamp_(-cfg.bound, cfg.bound)
                for pose in poses:
                    pose.copy_(torch.maximum(torch.minimum(pose, hi), lo))
        d = delta.detach().numpy().astype(np.float64)
    # the end states on the photo grids: the full mesh of c0 + delta posed, through K and the fitted camera
    from animallift.canon.shape_space import SHAPE_KEY_NAMES

    full = np.array(c0, np.float64)
    full[[SHAPE_KEY_NAMES.index(k) for k in cfg.keys]] += d
    v, j = template.shape(full)
    weights = template.dense_weights()
    ious, views = [], []
    for fit, m, (_, base_R), (rot, tpar), pose in zip(start, masks, probs, cams, poses):
        M = np.eye(4)
        M[:3, :3] = axis_angle_to_matrix_np(rot.detach().numpy()) @ base_R
        M[:3, 3] = _translation(tpar.detach()).numpy()
        p = pose.detach().numpy().astype(np.float32)
        posed = lbs_np(v, weights, j, p)
        ious.append(round(silhouette_iou(posed, template.faces, fit.K, M, m, fc.iou_max_side), 4))
        views.append((p, M))
    return d, tuple(ious), tuple(views), losses


REGIONS: dict[str, tuple[str, ...]] = {
    "head": ("face", "muzzle", "nose", "jaw", "ear"), "neck": ("neck", "throat"),
    "trunk": ("back", "flank", "belly", "chest", "rump"),
    "forelegs": ("upper_leg_front", "lower_leg_front", "paw_front"),
    "hindlegs": ("upper_leg_hind", "lower_leg_hind", "paw_hind"), "tail": ("tail", "tail_tip")}


def region_disagreement(template, world: np.ndarray, K: np.ndarray, M: np.ndarray, mask: np.ndarray,
                        max_side: int = 512) -> dict[str, tuple[float, float]]:
    """{region: (body pixels outside the mask, mask pixels outside the body nearest to the region)}, both as
    fractions of the mask's area, for the posed ``world`` body [N,3] seen through ``K``/``M`` on the photo grid:
    where the body is too big (first) and too small (second), by REGIONS of the template's parts."""
    import torch
    from scipy import ndimage

    from animallift.fit.camera import iou_grid, mask_on_grid, project
    from animallift.synth.render.raster import rasterize

    h, w = np.asarray(mask).shape[:2]
    gw, gh, g = iou_grid(w, h, max_side)
    target = mask_on_grid(mask, gw, gh)
    xy, z = project(world, K, M)
    screen = torch.from_numpy(np.concatenate([xy * g, z[:, None]], axis=1).astype(np.float32))
    face = rasterize(screen, torch.from_numpy(template.faces), gh, gw).face.numpy()
    covered = face >= 0
    part = np.full(face.shape, -1, np.int64)
    part[covered] = template.face_part[face[covered]]
    area = max(int(target.sum()), 1)
    out = {}
    if covered.any():
        idx = ndimage.distance_transform_edt(~covered, return_distances=False, return_indices=True)
        nearest = part[idx[0], idx[1]]
    else:
        nearest = part
    names = template.part_names
    for region, parts in REGIONS.items():
        ids = [names.index(p) for p in parts]
        over = np.isin(part, ids) & ~target
        under = np.isin(nearest, ids) & target & ~covered
        out[region] = (round(float(over.sum()) / area, 4), round(float(under.sum()) / area, 4))
    return out


def _soft_iou(prob, xy, z, sigma: float, interior: float):
    """Soft IoU of the projection against the crop target, the silhouette's interior counted as covered.

    The max-aggregated soft silhouette gives a pixel the sigmoid of its distance to the edges of the triangle it
    lies deepest in, so inside a body of small triangles coverage stays well below 1 (0.54 soft IoU where the hard
    one is 0.76, the dog photo at 96²), and a larger body with larger triangles scores better: a bias towards
    thick bodies and long limbs. Pixels deeper than ``interior`` pixels inside the hard silhouette are set to 1
    (no gradient there anyway); the outline band keeps the soft coverage and its gradients."""
    import torch
    from scipy import ndimage

    from animallift.fit.silhouette import hard_silhouette, soft_silhouette

    res = prob.cfg.res
    s = soft_silhouette(xy, prob.faces, res, res, sigma=sigma)
    if interior > 0:
        hard = hard_silhouette(xy.detach().numpy(), z.detach().numpy(), prob.faces_np, res, res)
        deep = torch.from_numpy(ndimage.distance_transform_edt(hard) > interior)
        s = torch.where(deep, torch.ones_like(s), s)
    inter = (s * prob.target).sum()
    return inter / (s.sum() + prob.target.sum() - inter).clamp(min=1e-6)


def with_steps(cfg: BaseFitConfig, steps: int, fit_steps: int | None = None) -> BaseFitConfig:
    """A copy of ``cfg`` with ``steps`` joint steps (and the per-photo fitter's ``fit_steps``)."""
    fit = cfg.fit if fit_steps is None else replace(cfg.fit, steps=fit_steps)
    return replace(cfg, steps=steps, fit=fit)
