"""Pinhole camera in the canonical frame (+X forward, +Y left, +Z up, metres), projection and camera samplers.

Image convention: pixel (row r, col c) has its centre at image coordinates (x, y) = (c + 0.5, r + 0.5); x grows
to the right, y grows downwards. Camera space: +Z is the viewing direction (depth > 0 in front of the camera),
+X image right, +Y image down (OpenCV convention).

Azimuth is measured in the ground plane from +X (camera in front of the head) towards +Y (camera on the animal's
left side); elevation is the angle above the ground plane (positive: camera looks down).
"""
from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass, field, replace

import numpy as np

TURNTABLE_AZIMUTHS = (0.0, 60.0, 120.0, 180.0, 240.0, 300.0)
TURNTABLE_ELEVATION = 15.0
TURNTABLE_FOV = 35.0


@dataclass(frozen=True)
class Camera:
    """A look-at pinhole camera.

    azimuth_deg / elevation_deg: direction from target to the eye (degrees, see module docstring).
    distance: eye–target distance in metres. fov_deg: full vertical (= horizontal, square images) field of view.
    target: look-at point [3] in the canonical frame (metres). roll_deg: rotation about the viewing axis.
    """

    azimuth_deg: float = 90.0
    elevation_deg: float = 15.0
    distance: float = 3.0
    fov_deg: float = 40.0
    target: tuple[float, float, float] = (0.0, 0.0, 0.4)
    roll_deg: float = 0.0
    framing: str = "full"
    """how the shot was composed (:data:`FRAMINGS`; metadata only, the geometry above says it all)"""

    # ---- geometry -------------------------------------------------------------------------------------------
    @property
    def eye(self) -> np.ndarray:
        """Camera centre float64 [3], canonical frame, metres."""
        az, el = math.radians(self.azimuth_deg), math.radians(self.elevation_deg)
        d = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        return np.asarray(self.target, dtype=np.float64) + self.distance * d

    def rotation(self) -> np.ndarray:
        """World→camera rotation float64 [3,3]; rows are the camera X (right), Y (down), Z (forward) axes."""
        fwd = np.asarray(self.target, dtype=np.float64) - self.eye
        fwd /= np.linalg.norm(fwd)
        up = np.array([0.0, 0.0, 1.0])
        if abs(float(fwd @ up)) > 0.999:  # looking straight down/up: pick a stable up vector
            up = np.array([1.0, 0.0, 0.0])
        right = np.cross(fwd, up)
        right /= np.linalg.norm(right)
        down = np.cross(fwd, right)
        if self.roll_deg:
            r = math.radians(self.roll_deg)
            right, down = (math.cos(r) * right + math.sin(r) * down, -math.sin(r) * right + math.cos(r) * down)
        return np.stack([right, down, fwd])

    def focal_px(self, res: int) -> float:
        """Focal length in pixels for a square image of res×res pixels."""
        return 0.5 * res / math.tan(0.5 * math.radians(self.fov_deg))

    def focal_mm(self, sensor_mm: float = 36.0) -> float:
        """Equivalent focal length in millimetres for a square sensor of sensor_mm."""
        return 0.5 * sensor_mm / math.tan(0.5 * math.radians(self.fov_deg))

    def to_camera(self, points: np.ndarray) -> np.ndarray:
        """Canonical-frame points [...,3] → camera-space points [...,3] (float64)."""
        p = np.asarray(points, dtype=np.float64) - self.eye
        return p @ self.rotation().T

    def project(self, points: np.ndarray, res: int) -> tuple[np.ndarray, np.ndarray]:
        """Canonical points [...,3] → (image xy float64 [...,2] in pixels, depth float64 [...] in metres).

        Points behind the camera get depth ≤ 0 and meaningless xy; callers drop them.
        """
        pc = self.to_camera(points)
        z = pc[..., 2]
        f = self.focal_px(res)
        zs = np.where(np.abs(z) < 1e-9, 1e-9, z)
        xy = np.stack([f * pc[..., 0] / zs + 0.5 * res, f * pc[..., 1] / zs + 0.5 * res], axis=-1)
        return xy, z

    def rays(self, res: int) -> tuple[np.ndarray, np.ndarray]:
        """Per-pixel rays: (origin float64 [3], unit directions float32 [res,res,3]) in the canonical frame.

        Cached per (camera, res): the background and the ground shadow both need them. Treat as read-only."""
        return _rays(self, res)

    def to_dict(self) -> dict:
        """JSON-able description (for meta.json)."""
        out = asdict(self)
        out["target"] = [float(v) for v in self.target]
        out["eye"] = [float(v) for v in self.eye]
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "Camera":
        keys = ("azimuth_deg", "elevation_deg", "distance", "fov_deg", "roll_deg")
        return cls(**{k: float(d[k]) for k in keys if k in d}, target=tuple(float(v) for v in d["target"]),
                   framing=str(d.get("framing", "full")))


@functools.lru_cache(maxsize=4)
def _rays(cam: Camera, res: int) -> tuple[np.ndarray, np.ndarray]:
    f = cam.focal_px(res)
    c = ((np.arange(res) + 0.5 - 0.5 * res) / f).astype(np.float32)
    x, y = np.meshgrid(c, c, indexing="xy")
    d = np.stack([x, y, np.ones_like(x)], axis=-1) @ cam.rotation().astype(np.float32)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    d.setflags(write=False)
    return cam.eye, d


def _bounds(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Centre [3] of the axis-aligned box of points [...,3] and the radius of its bounding sphere."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    lo, hi = p.min(0), p.max(0)
    return 0.5 * (lo + hi), 0.5 * float(np.linalg.norm(hi - lo))


def fit_distance(points: np.ndarray, cam: Camera, fill: float, iters: int = 3) -> Camera:
    """Move `cam` along its viewing axis so the projected extent of points [...,3] (its larger side, measured
    from the image centre) spans `fill` of the image."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(p) > 4096:  # a strided subset is plenty for an extent
        p = p[:: len(p) // 4096 + 1]
    tan_half = math.tan(0.5 * math.radians(cam.fov_deg))
    for _ in range(iters):
        pc = cam.to_camera(p)
        z = np.maximum(pc[:, 2], 1e-3)
        ext = max(np.abs(pc[:, 0] / z).max(), np.abs(pc[:, 1] / z).max()) / tan_half  # 1 = touches the edge
        if not np.isfinite(ext) or ext <= 0:
            break
        # extent ∝ 1/depth: scale the distance of the scene's centre of mass from the eye
        zc = float(np.median(z))
        new_d = max(cam.distance + zc * (ext / fill - 1.0), 1e-2)
        cam = replace(cam, distance=new_d)
    return cam


def framing_distance(radius: float, fov_deg: float, fill: float) -> float:
    """Distance at which a sphere of `radius` spans `fill` (0–1] of the image height."""
    half = math.radians(fov_deg) * 0.5
    return radius / (fill * math.sin(half))


@dataclass(frozen=True)
class CameraSamplerConfig:
    """Ranges of the random training camera (uniform in each interval)."""

    elevation_deg: tuple[float, float] = (-5.0, 35.0)
    fov_deg: tuple[float, float] = (22.0, 60.0)
    fill: tuple[float, float] = (0.55, 0.95)
    """projected extent of the animal (its larger side) as a fraction of the image size"""
    target_jitter: float = 0.08
    """look-at offset as a fraction of the bounding radius (animal not always centred)"""
    roll_deg: float = 4.0
    azimuth_deg: tuple[float, float] = field(default=(0.0, 360.0))
    min_eye_height: float = 0.1
    """lowest eye height above the ground plane z = 0 (metres): a low elevation with a low target would
    otherwise put the eye under the ground, which no photo shows"""


def sample_camera(points: np.ndarray, seed: int, config: CameraSamplerConfig = CameraSamplerConfig()) -> Camera:
    """Random camera framing the animal given by points [...,3] (vertices and/or strand points); seeded."""
    rng = np.random.default_rng(seed)
    centre, radius = _bounds(points)
    az = float(rng.uniform(*config.azimuth_deg)) % 360.0
    el = float(rng.uniform(*config.elevation_deg))
    fov = float(rng.uniform(*config.fov_deg))
    fill = float(rng.uniform(*config.fill))
    target = centre + rng.normal(size=3) * config.target_jitter * radius
    roll = float(rng.uniform(-config.roll_deg, config.roll_deg))
    cam = Camera(az, el, framing_distance(radius, fov, fill), fov, tuple(float(v) for v in target), roll)
    cam = fit_distance(points, cam, fill)
    for _ in range(4):  # raise the elevation until the eye clears the ground (reframing moves it a little)
        if cam.eye[2] >= config.min_eye_height - 1e-9:
            break
        need = (config.min_eye_height - cam.target[2]) / cam.distance
        el = max(cam.elevation_deg, math.degrees(math.asin(min(1.0, need))) + 0.5)
        cam = fit_distance(points, replace(cam, elevation_deg=el), fill)
    return cam


FRAMINGS: tuple[str, ...] = ("full", "three_quarter", "head")


@dataclass(frozen=True)
class PhotoFramingConfig:
    """How people photograph animals (the devset and ImageNet): mostly from the front half, the animal filling
    the frame, often partly cut off, sometimes a head portrait. Uniform in each interval."""

    weights: tuple[float, float, float] = (0.45, 0.35, 0.20)
    """share of each :data:`FRAMINGS` kind"""
    front_share: float = 0.8
    """share of cameras within ``front_azimuth_deg`` of the animal's front (the face visible)"""
    front_azimuth_deg: float = 115.0
    elevation_deg: tuple[float, float] = (-4.0, 30.0)
    fov_deg: tuple[float, float] = (24.0, 55.0)
    full_fill: tuple[float, float] = (0.78, 1.0)
    """full body: projected extent (larger side, from the image centre) as a fraction of the half-image"""
    cut_toward_head: tuple[float, float] = (0.0, 0.8)
    """three-quarter: the framed part starts this fraction of the centre→head distance behind the
    mid-point between body centre and tail end (0: about the hips; larger: chest and head only)"""
    head_fill: tuple[float, float] = (0.5, 0.85)
    """head portrait: extent of the head (incl. ears) as a fraction of the half-image"""
    roll_deg: float = 4.0
    min_eye_height: float = 0.1


def sample_photo_camera(points: np.ndarray, seed: int, head: np.ndarray | None = None,
                        config: PhotoFramingConfig = PhotoFramingConfig()) -> Camera:
    """Random photo-like camera: full body, three-quarter (partly cut off) or head portrait; seeded.

    points [...,3]: the whole animal (vertices and strand points); head [H,3]: its head points (face, muzzle,
    ears; None: full-body shots only). Canonical frame, metres."""
    rng = np.random.default_rng(seed)
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    centre, radius = _bounds(pts)
    kind = FRAMINGS[int(rng.choice(3, p=np.asarray(config.weights) / sum(config.weights)))]
    if head is None or len(head) == 0:
        kind = "full"
    front = rng.uniform() < config.front_share or kind == "head"
    az = float(rng.uniform(-config.front_azimuth_deg, config.front_azimuth_deg)) if front \
        else float(rng.uniform(0.0, 360.0))
    if kind == "head":
        az = float(np.clip(az, -80.0, 80.0))
    # the animal faces its own +X: its yaw comes from the body axis (root orientation of the pose)
    az = (az + _heading_deg(pts, head)) % 360.0
    el = float(rng.uniform(*config.elevation_deg))
    fov = float(rng.uniform(*config.fov_deg))
    roll = float(rng.uniform(-config.roll_deg, config.roll_deg))
    if kind == "full":
        fill, frame_pts = float(rng.uniform(*config.full_fill)), pts
        target = centre + rng.normal(size=3) * 0.05 * radius
    elif kind == "three_quarter":
        # the front of the animal (head, chest, forelegs) fills the frame; the rear runs out of it
        hc = np.asarray(head, dtype=np.float64).mean(0)
        axis = hc - centre
        span = float(np.linalg.norm(axis)) + 1e-9
        along = (pts - centre) @ (axis / span)
        frame_pts = pts[along >= float(rng.uniform(*config.cut_toward_head)) * span - 0.5 * span]
        fill = float(rng.uniform(*config.full_fill))
        fc, fr = _bounds(frame_pts)
        target = fc + rng.normal(size=3) * 0.05 * fr
    else:
        hp = np.asarray(head, dtype=np.float64)
        fill, frame_pts = float(rng.uniform(*config.head_fill)), hp
        hc, hr = _bounds(hp)
        target = hc + rng.normal(size=3) * 0.1 * hr + np.array([0.0, 0.0, -0.25 * hr])
    cam = Camera(az, el, framing_distance(radius, fov, fill), fov, tuple(float(v) for v in target), roll, kind)
    cam = fit_distance(frame_pts, cam, fill)
    for _ in range(4):  # raise the elevation until the eye clears the ground
        if cam.eye[2] >= config.min_eye_height - 1e-9:
            break
        need = (config.min_eye_height - cam.target[2]) / cam.distance
        el = max(cam.elevation_deg, math.degrees(math.asin(min(1.0, need))) + 0.5)
        cam = fit_distance(frame_pts, replace(cam, elevation_deg=el), fill)
    if kind != "full":  # the eye must not sit inside the animal: keep it outside the bounding sphere's core
        near = float(np.min(np.linalg.norm(pts[:: max(1, len(pts) // 4096)] - cam.eye, axis=1)))
        if near < 0.05:
            cam = replace(cam, distance=cam.distance + 0.05 - near)
    return cam


def _heading_deg(pts: np.ndarray, head: np.ndarray | None) -> float:
    """Azimuth (degrees, from +X towards +Y) of the direction body centre → head in the ground plane (0 when
    unknown): a posed animal may be turned by its root orientation."""
    if head is None or len(head) == 0:
        return 0.0
    d = np.asarray(head, dtype=np.float64).mean(0) - pts.mean(0)
    if math.hypot(d[0], d[1]) < 1e-6:
        return 0.0
    return math.degrees(math.atan2(d[1], d[0]))


def turntable_cameras(points: np.ndarray, elevation_deg: float = TURNTABLE_ELEVATION,
                      fov_deg: float = TURNTABLE_FOV, fill: float = 0.85) -> list[Camera]:
    """The uniform 6-view turntable (azimuths 0, 60, …, 300 at a fixed elevation) framing points [...,3]."""
    centre, radius = _bounds(points)
    tgt = tuple(float(v) for v in centre)
    # one distance for all six views (the widest view decides), so scale is comparable across the turntable
    dist = max(fit_distance(points, Camera(az, elevation_deg, framing_distance(radius, fov_deg, fill), fov_deg,
                                           tgt, 0.0), fill).distance for az in TURNTABLE_AZIMUTHS)
    return [Camera(az, elevation_deg, dist, fov_deg, tgt, 0.0) for az in TURNTABLE_AZIMUTHS]
