"""Fit camera and pose of a rigged body to a photo's animal mask (the ``photo_fit`` stage's domain code).

1. Working crop: a square around the mask's box (``margin`` on each side) at ``res`` pixels; the camera is a
   pinhole with ``fov_deg`` across the photo's longer side (a photo carries no focal length we can trust, and
   a silhouette cannot tell focal length from distance), so only its pose is fitted.
2. Initialisation: key poses of the pose pool (standing, sitting, lying on the belly and on the side;
   :mod:`animallift.synth.poses`, feet planted) seen from several azimuths, each framed on the mask box; the
   ``keep`` best by hard IoU get a camera-only fit, the best of those is refined.
3. Refinement: Adam on camera rotation and translation and on all 35 joints' axis-angle (the root's global
   orientation included), projected into :data:`animallift.synth.pose_limits.LIMITS` after every step; loss
   1 − soft IoU (:func:`animallift.fit.silhouette.soft_silhouette`) + ``prior`` × the pose's squared distance
   from its key pose in units of the pose pool's noise. The loop runs on the template two subdivision levels
   coarser (388 of its vertices, on its surface): at 96² it draws nearly the same silhouette, and a step costs a
   third (the crop's resolution matters for the fit, the mesh's does not: benchmarks/RESULTS.md, "Photo fit").
4. The posed body is put on the ground (z = 0) and the camera moved with it, so the returned pose + ``trans``
   and ``world_to_camera`` describe the same picture.

Deterministic: no random draws beyond the pose pool's seeded ones; the torch work runs on one thread.
"""
from __future__ import annotations

import contextlib
import functools
from dataclasses import dataclass, replace

import numpy as np

from animallift.fields import param


@dataclass(frozen=True)
class FitConfig:
    """How the body is fitted: the photo_fit stage's params (``--set photo_fit.NAME=value``)."""
    res: int = param(96, "side of the working crop around the mask, pixels", ge=16, le=512)
    margin: float = param(0.15, "crop border around the mask box, as a fraction of its longer side", ge=0.0, le=2.0)
    fov_deg: float = param(55.0, "assumed field of view across the photo's longer side, degrees", gt=1.0, lt=170.0)
    poses: tuple[str, ...] = param(("stand", "sit", "lie_sternal", "lie_lateral"),
                                   "pose-pool key poses tried as initialisation")
    azimuths: tuple[float, ...] = param((90.0, -90.0, 45.0, -45.0, 135.0, -135.0, 0.0),
                                        "camera azimuths tried, degrees (90: the animal's left side, head towards "
                                        "image left)", ge=-360.0, le=360.0)
    elevation_deg: float = param(10.0, "camera elevation of the initialisations, degrees", ge=-89.0, le=89.0)
    keep: int = param(2, "initialisations (key pose x azimuth) refined by a camera-only fit", ge=1, le=21)
    camera_steps: int = param(10, "camera-only steps for each kept initialisation", ge=0, le=2000)
    steps: int = param(50, "Adam steps on camera + pose", ge=0, le=2000)
    lr_camera: float = param(0.02, "Adam learning rate of the camera", gt=0.0, le=1.0)
    lr_pose: float = param(0.03, "Adam learning rate of the joints' axis-angle", gt=0.0, le=1.0)
    prior: float = param(0.01, "weight of the pose prior (squared distance from the key pose in pose-pool noise "
                               "units)", ge=0.0, le=100.0)
    chamfer: float = param(1.0, "weight of the 2D chamfer terms (crop pixels / crop side): projected vertices "
                                "outside the mask pulled in by its distance transform, mask pixels towards their "
                                "nearest projected vertex; the soft silhouette only has gradients within a few "
                                "sigma of an outline, these reach a leg that lies 10 pixels off", ge=0.0, le=100.0)
    sigma: tuple[float, float] = param((1.0, 0.5), "soft-edge width in crop pixels, first and last step (coarse "
                                                   "to fine)", gt=0.0, le=32.0)
    chamfer_pixels: int = param(400, "about this many mask pixels (an evenly spread subset) pulled towards the "
                                     "projected vertices", ge=1, le=100_000)
    fine_steps: int = param(0, "of steps, the last ones run on the mesh one level below the template (coarse to "
                               "fine; 0: all on the coarse mesh)", ge=0, le=2000)
    coarse: int = param(2, "subdivision levels below the template's of the mesh the fit optimises (its vertices "
                           "are the template's first ones, on its surface); the recorded IoU is always read on "
                           "the full mesh", ge=1, le=2)
    seed: int = param(0, "seed of the pose-pool key poses", ge=0, le=2**63 - 1)
    iou_max_side: int = param(512, "the recorded IoU is read on the photo grid shrunk to this longer side", ge=16,
                              le=4096)

    def __post_init__(self):  # a ValueError here is the params check's one line naming the param
        from animallift.synth.poses import POSES

        unknown = [p for p in self.poses if p not in POSES]
        if not self.poses or unknown:
            raise ValueError(f"poses: {'no pose given' if not self.poses else f'unknown pose {unknown[0]!r}'}; "
                             f"give names of the pose pool: {', '.join(POSES)}")
        if not self.azimuths:
            raise ValueError("azimuths: give at least one camera azimuth, e.g. [90.0]")
        if self.fine_steps > self.steps:
            raise ValueError(f"fine_steps: {self.fine_steps} is more than steps ({self.steps}); give at most steps")


@dataclass(frozen=True)
class PhotoFit:
    """A fitted view of the asset.

    image_size (W, H) of the photo; K float64 [3,3] in its pixels; world_to_camera float64 [4,4] from the
    canonical frame (+X fwd, +Y left, +Z up, metres) to an OpenCV camera; pose float32 [35,3] SMAL axis-angle and
    trans float32 [3] (metres, canonical) with the body on the ground; iou: hard silhouette IoU against the mask
    (:func:`animallift.fit.camera.silhouette_iou`); init: the key pose and azimuth it started from.
    """

    image_size: tuple[int, int]
    K: np.ndarray
    world_to_camera: np.ndarray
    pose: np.ndarray
    trans: np.ndarray
    iou: float
    init: tuple[str, float]


@contextlib.contextmanager
def _one_thread():
    import torch

    n = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(n)


def _box(mask: np.ndarray) -> tuple[float, float, float, float]:
    rows, cols = np.nonzero(mask)
    return float(cols.min()), float(rows.min()), float(cols.max() + 1), float(rows.max() + 1)


def _crop(mask: np.ndarray, cfg: FitConfig) -> tuple[np.ndarray, float, float, float]:
    """(float32 [res,res] target coverage, crop origin x, y in photo pixels, scale crop px per photo px)."""
    from animallift.preprocess import crop_square

    x0, y0, x1, y1 = _box(mask)
    side = max(x1 - x0, y1 - y0) * (1.0 + 2.0 * cfg.margin)
    ox, oy = int(np.floor(0.5 * (x0 + x1) - 0.5 * side)), int(np.floor(0.5 * (y0 + y1) - 0.5 * side))
    side = int(np.ceil(side))
    m = np.repeat(mask.astype(np.float32)[..., None], 3, axis=2)
    target = crop_square(m, (ox, oy, ox + side, oy + side), cfg.res, fill=0.0)[0]
    return target, float(ox), float(oy), cfg.res / side


def _key_poses(template, joints: np.ndarray, species: str, cfg: FitConfig) -> list[tuple[str, np.ndarray]]:
    from animallift.synth.pose_apply import plant_feet
    from animallift.synth.poses import CATEGORIES, POSES

    species = species if species in CATEGORIES else "dog"
    out = []
    for i, name in enumerate(cfg.poses):
        rng = np.random.default_rng(np.random.SeedSequence([int(cfg.seed), i]))
        p = POSES[name](rng, species)
        pose = plant_feet(p.pose, joints, p.contacts, p.swing) if sum(p.contacts) >= 2 else p.pose
        out.append((name, np.asarray(pose, np.float32)))
    return out


def _look(azimuth: float, elevation: float) -> np.ndarray:
    from animallift.synth.render.camera import Camera

    return Camera(azimuth_deg=azimuth, elevation_deg=elevation, target=(0.0, 0.0, 0.0)).rotation()


def _frame(points: np.ndarray, R: np.ndarray, Kc: np.ndarray, box: tuple[float, float, float, float]
           ) -> np.ndarray:
    """Camera translation [3] that puts ``points`` (rotated by ``R``) over the crop-pixel ``box``: its area by
    depth, its centre by x/y (weak perspective)."""
    q = points @ R.T
    lo, hi = q.min(0), q.max(0)
    f = Kc[0, 0]
    bw, bh = max(box[2] - box[0], 1.0), max(box[3] - box[1], 1.0)
    tz = f * np.sqrt(max(hi[0] - lo[0], 1e-3) * max(hi[1] - lo[1], 1e-3) / (bw * bh)) - 0.5 * (lo[2] + hi[2])
    depth = tz + 0.5 * (lo[2] + hi[2])
    tx = (0.5 * (box[0] + box[2]) - Kc[0, 2]) / f * depth - 0.5 * (lo[0] + hi[0])
    ty = (0.5 * (box[1] + box[3]) - Kc[1, 2]) / f * depth - 0.5 * (lo[1] + hi[1])
    return np.array([tx, ty, tz])


@functools.lru_cache(maxsize=4)
def coarse_mesh(levels: int, n_vertices: int, drop: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """(vertex ids int64 [n], triangles int64 [f,3] into those ids' order): the template ``drop`` subdivision
    levels coarser. Catmull–Clark keeps the coarser level's vertices first, so they are the first n vertices of the
    fine mesh and lie on its surface; a quarter of the triangles draw nearly the same silhouette."""
    from animallift.canon.cage import build_cage
    from animallift.canon.subdivision import subdivide

    cage = build_cage()
    quads = subdivide(cage.quads, len(cage.vertices), max(levels - drop, 0)).quads
    n = int(quads.max()) + 1
    if n > n_vertices:
        raise ValueError(f"coarse mesh of {n} vertices does not nest in a template of {n_vertices}")
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]], axis=0)
    return np.arange(n, dtype=np.int64), tris.astype(np.int64)


class _Problem:
    """The torch side: rest body (the coarse mesh), skinning, projection into the crop, soft silhouette."""

    def __init__(self, template, vertices: np.ndarray, joints: np.ndarray, Kc: np.ndarray, target: np.ndarray,
                 cfg: FitConfig):
        import torch

        self.torch = torch
        ids, tris = coarse_mesh(int(template.config.levels), len(template.vertices), int(cfg.coarse))
        self.ids = ids
        self.cfg = cfg
        self.v = torch.from_numpy(np.asarray(vertices, np.float32)[ids])
        self.j = torch.from_numpy(np.asarray(joints, np.float32))
        self.w = torch.from_numpy(template.dense_weights()[ids])
        self.faces = torch.from_numpy(tris)
        self.faces_np = tris
        self.K = torch.from_numpy(Kc.astype(np.float32))
        self.target = torch.from_numpy(target.astype(np.float32))
        from scipy import ndimage

        inside = target > 0.5
        self.dt = torch.from_numpy(ndimage.distance_transform_edt(~inside).astype(np.float32))[None, None]
        rows, cols = np.nonzero(inside)
        step = max(1, len(rows) // cfg.chamfer_pixels)  # a fixed, evenly spread subset of the mask's pixels
        self.mask_px = torch.from_numpy(np.stack([cols[::step] + 0.5, rows[::step] + 0.5], 1).astype(np.float32))

    def chamfer(self, xy):
        """Both 2D chamfer terms in units of the crop side."""
        import torch.nn.functional as F

        res = self.cfg.res
        grid = (xy / res * 2.0 - 1.0)[None, None]  # pixel coordinates -> grid_sample's [-1, 1] (align_corners=False)
        out = F.grid_sample(self.dt, grid, mode="bilinear", padding_mode="border", align_corners=False)[0, 0, 0]
        cover = self.torch.cdist(self.mask_px, xy).min(dim=1).values if len(self.mask_px) else xy.new_zeros(1)
        return (out.mean() + cover.mean()) / res

    def posed(self, pose):
        from animallift.canon.lbs import lbs

        return lbs(self.v, self.w, self.j, pose)

    def project(self, pts, rot_aa, base_R, t):
        from animallift.canon.lbs import axis_angle_to_matrix

        R = axis_angle_to_matrix(rot_aa) @ base_R
        p = pts @ R.T + t
        z = p[:, 2].clamp(min=1e-3)
        xy = (p @ self.K.T)[:, :2] / z[:, None]
        return xy, p[:, 2]

    def soft_iou(self, xy, sigma):
        from animallift.fit.silhouette import soft_silhouette

        s = soft_silhouette(xy, self.faces, self.cfg.res, self.cfg.res, sigma=sigma)
        inter = (s * self.target).sum()
        return inter / (s.sum() + self.target.sum() - inter).clamp(min=1e-6)

    def hard_iou(self, xy, z) -> float:
        from animallift.fit.silhouette import hard_silhouette, iou

        sil = hard_silhouette(xy.detach().numpy(), z.detach().numpy(), self.faces_np, self.cfg.res, self.cfg.res)
        return iou(sil, self.target.numpy() > 0.5)


def _translation(t):
    """(tx/tz, ty/tz, log tz) parameters -> camera translation: image-plane offsets and depth on one scale."""
    import torch

    tz = torch.exp(t[2])
    return torch.stack([t[0] * tz, t[1] * tz, tz])


def _params(t: np.ndarray) -> np.ndarray:
    return np.array([t[0] / t[2], t[1] / t[2], np.log(max(t[2], 1e-3))])


class _Adam:
    """Adam (Kingma & Ba) on a few tensors, each with its learning rate. torch.optim would do the same, but
    importing it pulls in torch._dynamo: seconds of start-up on every run for a dozen lines of arithmetic."""

    def __init__(self, params, betas=(0.9, 0.999), eps=1e-8):
        import torch

        self.params = params
        self.betas, self.eps, self.t = betas, eps, 0
        self.m = [torch.zeros_like(p) for p, _ in params]
        self.v = [torch.zeros_like(p) for p, _ in params]

    def step(self):
        import torch

        self.t += 1
        b1, b2 = self.betas
        with torch.no_grad():
            for (p, lr), m, v in zip(self.params, self.m, self.v):
                if p.grad is None:
                    continue
                m.mul_(b1).add_(p.grad, alpha=1 - b1)
                v.mul_(b2).addcmul_(p.grad, p.grad, value=1 - b2)
                denom = (v / (1 - b2 ** self.t)).sqrt_().add_(self.eps)
                p.addcdiv_(m, denom, value=-lr / (1 - b1 ** self.t))
                p.grad = None


def _optimise(prob: _Problem, pose0: np.ndarray, base_R: np.ndarray, t0: np.ndarray, steps: int, with_pose: bool,
              prior_pose: np.ndarray | None = None):
    """Adam steps from ``pose0``, the prior pulling towards ``prior_pose`` (default ``pose0``); returns (pose
    float32 [35,3], rotation delta [3], translation params [3], hard IoU)."""
    import torch

    from animallift.synth.pose_limits import LIMITS, NOISE_STD

    cfg = prob.cfg
    rot = torch.zeros(3, requires_grad=True)
    tpar = torch.tensor(_params(t0), dtype=torch.float32, requires_grad=True)
    pose = torch.tensor(pose0, dtype=torch.float32, requires_grad=with_pose)
    base = torch.from_numpy(base_R.astype(np.float32))
    opt = _Adam([(rot, cfg.lr_camera), (tpar, cfg.lr_camera)] + ([(pose, cfg.lr_pose)] if with_pose else []))
    lo = torch.from_numpy(LIMITS[..., 0].astype(np.float32))
    hi = torch.from_numpy(LIMITS[..., 1].astype(np.float32))
    std = torch.from_numpy(np.maximum(NOISE_STD, 0.05).astype(np.float32))
    p0 = torch.from_numpy((pose0 if prior_pose is None else prior_pose).astype(np.float32))
    fixed = None if with_pose else prob.posed(pose).detach()
    for k in range(steps):
        a = k / max(steps - 1, 1)
        sigma = cfg.sigma[0] * (1 - a) + cfg.sigma[1] * a
        pts = prob.posed(pose) if with_pose else fixed
        xy, _ = prob.project(pts, rot, base, _translation(tpar))
        loss = 1.0 - prob.soft_iou(xy, sigma) + cfg.chamfer * prob.chamfer(xy)
        if with_pose:
            loss = loss + cfg.prior * (((pose - p0) / std) ** 2).mean()
        loss.backward()
        opt.step()
        if with_pose:
            with torch.no_grad():
                pose.copy_(torch.maximum(torch.minimum(pose, hi), lo))
    with torch.no_grad():
        pts = prob.posed(pose) if with_pose else fixed
        xy, z = prob.project(pts, rot, base, _translation(tpar))
        score = prob.hard_iou(xy, z)
    return pose.detach().numpy().copy(), rot.detach().numpy().copy(), tpar.detach().numpy().copy(), score


def fit_photo(mask: np.ndarray, template, vertices: np.ndarray, joints: np.ndarray, species: str = "dog",
              cfg: FitConfig = FitConfig()) -> PhotoFit:
    """Fit the rest body (``vertices`` [N,3], ``joints`` [35,3], canonical, on ``template``'s topology and
    skin) to the photo ``mask`` [H,W] (above half its maximum = animal). An empty mask fits the whole frame's centre half."""
    import torch

    from animallift.canon.lbs import axis_angle_to_matrix_np, lbs_np
    from animallift.fit.camera import default_intrinsics, silhouette_iou
    from animallift.synth.pose_apply import place_on_ground

    m = np.asarray(mask, np.float32)
    mask = given = m > 0.5 * max(float(m.max()), 1e-12)  # the recognizer's mask is soft (0-255): its half level
    h, w = mask.shape
    if not mask.any():  # nothing to fit to: a box in the middle keeps the output defined (and the IoU says 0)
        mask = np.zeros_like(mask)
        mask[h // 4: h - h // 4, w // 4: w - w // 4] = True
    K = default_intrinsics(w, h, cfg.fov_deg)
    target, ox, oy, s = _crop(mask, cfg)
    Kc = np.array([[K[0, 0] * s, 0.0, (K[0, 2] - ox) * s], [0.0, K[1, 1] * s, (K[1, 2] - oy) * s], [0, 0, 1.0]])
    rows, cols = np.nonzero(target > 0.5)
    box = (float(cols.min()), float(rows.min()), float(cols.max() + 1), float(rows.max() + 1)) if len(rows) else \
        (0.0, 0.0, float(cfg.res), float(cfg.res))
    weights = template.dense_weights()

    with _one_thread(), torch.inference_mode(False):
        prob = _Problem(template, vertices, joints, Kc, target, cfg)
        cands = []
        for name, pose in _key_poses(template, joints, species, cfg):
            pts = lbs_np(vertices[prob.ids], weights[prob.ids], joints, pose)
            centre = 0.5 * (pts.min(0) + pts.max(0))
            for az in cfg.azimuths:
                R = _look(az, cfg.elevation_deg)
                t = _frame(pts - centre, R, Kc, box) - R @ centre
                with torch.no_grad():
                    xy, z = prob.project(torch.from_numpy(pts), torch.zeros(3), torch.from_numpy(R.astype(np.float32)),
                                         torch.from_numpy(t.astype(np.float32)))
                cands.append((prob.hard_iou(xy, z), name, az, pose, R, t))
        cands.sort(key=lambda c: -c[0])  # stable: ties keep the config order
        best = None
        for _, name, az, pose, R, t in cands[: cfg.keep]:
            _, rot, tpar, score = _optimise(prob, pose, R, t, cfg.camera_steps, with_pose=False)
            if best is None or score > best[0]:
                best = (score, name, az, pose, axis_angle_to_matrix_np(rot) @ R, tpar)
        _, name, az, pose0, R0, tpar0 = best
        t0 = _translation(torch.from_numpy(tpar0.astype(np.float32))).numpy().astype(np.float64)
        coarse_steps = cfg.steps - cfg.fine_steps if cfg.coarse > 1 else cfg.steps
        pose, rot, tpar, _ = _optimise(prob, pose0, R0, t0, coarse_steps, with_pose=True)
        Rc = axis_angle_to_matrix_np(rot) @ R0
        tc = _translation(torch.from_numpy(tpar.astype(np.float32))).numpy().astype(np.float64)
        if coarse_steps < cfg.steps:  # coarse to fine: the last steps on the mesh one level below the template
            fine = _Problem(template, vertices, joints, Kc, target, replace(cfg, coarse=1))
            pose, rot, tpar, _ = _optimise(fine, pose, Rc, tc, cfg.steps - coarse_steps, with_pose=True,
                                           prior_pose=pose0)
            Rc = axis_angle_to_matrix_np(rot) @ Rc
            tc = _translation(torch.from_numpy(tpar.astype(np.float32))).numpy().astype(np.float64)

    from animallift.synth.pose_limits import clamp

    pose = clamp(pose)
    posed = lbs_np(vertices, weights, joints, pose)
    trans = place_on_ground(posed, joints)
    M = np.eye(4)
    M[:3, :3] = Rc
    M[:3, 3] = tc - Rc @ trans.astype(np.float64)   # the camera follows the body onto the ground
    score = silhouette_iou(posed + trans, template.faces, K, M, given, cfg.iou_max_side)  # 0 for an empty mask
    return PhotoFit(image_size=(int(w), int(h)), K=K, world_to_camera=M, pose=pose, trans=trans.astype(np.float32),
                    iou=float(score), init=(name, float(az)))
