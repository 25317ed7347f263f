"""A toy registry of small, real numpy stages with the same DAG shape as the real pipeline.

Used by the engine tests and benchmarks/bench_pipeline.py (the real stages need trained torch models).
Each stage appends its name to the file named by $TOY_LOG, if set: an account of what ran that does not
depend on the engine's own records. An image whose bytes start with b"FAIL", or whose file name starts with
"fail", makes encode raise (a bug); b"BADI" / "badi" makes it raise InputError (a bad input); a file name
starting with "crash" ends the process (run it in a worker only).
"""
from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from animallift.engine.codecs import DirectoryArtifact
from animallift.engine.stage import ImageInput, Registry, declare
from animallift.errors import InputError
from animallift.fields import array, param

MOD = (__name__,)


def _log(stage: str) -> None:
    path = os.environ.get("TOY_LOG")
    if path:
        with open(path, "a") as fh:
            fh.write(stage + "\n")


@dataclass(frozen=True)
class Features:
    tokens: np.ndarray = array("float32", "D")


@dataclass(frozen=True)
class Mesh:
    vertices: np.ndarray = array("float32", "N", 3)


@dataclass(frozen=True)
class FurMaps:
    offsets: np.ndarray = array("float32", "H", "W", "S", 3)
    density: np.ndarray = array("float32", "H", "W")


@dataclass(frozen=True)
class Latent:
    z: np.ndarray = array("float32", "C", "h", "w")


@dataclass(frozen=True)
class Image:
    rgb: np.ndarray = array("uint8", "H", "W", 3)


@dataclass(frozen=True)
class Curves:
    points: np.ndarray = array("float32", "M", "P", 3)
    roots: np.ndarray = array("float32", "M", 3)
    label: str = "toy"  # a non-array field: stored as JSON


@dataclass(frozen=True)
class EncodeP:
    dim: int = param(16, "feature length")
    scale: float = param(1.0, "feature scale")
    weights: str = param("", "optional weights file (enters the key by digest)", file=True)


def encode(p: EncodeP, *, image: ImageInput) -> Features:
    _log("encode")
    data = np.frombuffer(open(image.path, "rb").read(), np.uint8)
    name = os.path.basename(image.path)
    if data[:4].tobytes() == b"FAIL" or name.startswith("fail"):
        raise ValueError("toy encoder cannot read this image")
    if data[:4].tobytes() == b"BADI" or name.startswith("badi"):
        raise InputError("toy image is marked bad; give another image")
    if name.startswith("crash"):  # the process dies (a worker killed, out of memory): only ever in a worker
        os._exit(3)
    hist = np.bincount(data, minlength=256).astype(np.float32)
    feat = hist.reshape(p.dim, -1).sum(1) * p.scale / max(1, data.size)
    if p.weights:
        feat = feat + np.frombuffer(open(p.weights, "rb").read(), np.uint8).sum() * 1e-3
    return Features(feat.astype(np.float32))


@dataclass(frozen=True)
class GeomP:
    vertices: int = param(64, "vertex count")


def geometry(p: GeomP, *, encode: Features) -> Mesh:
    _log("geometry")
    t = np.linspace(0, 1, p.vertices, dtype=np.float32)
    f = encode.tokens
    v = np.stack([t, np.sin(t * 6 + f[0]), np.cos(t * 6 + f[1])], -1).astype(np.float32)
    return Mesh(v)


@dataclass(frozen=True)
class FurP:
    res: int = param(8, "fur UV resolution")
    points: int = param(4, "points per strand")
    length: float = param(0.02, "strand length, metres")


def fur(p: FurP, *, encode: Features) -> FurMaps:
    _log("fur")
    rng = np.random.default_rng(int(encode.tokens.sum() * 1e6) % (2**32))
    offsets = rng.normal(0, p.length, (p.res, p.res, p.points - 1, 3)).astype(np.float32)
    return FurMaps(offsets, np.full((p.res, p.res), 2.0, np.float32))


@dataclass(frozen=True)
class FlowP:
    steps: int = param(50, "sampler steps")
    cfg_scale: float = param(3.0, "classifier-free guidance scale")
    seed: int = param(0, "sampler seed")


def texture_flow(p: FlowP, *, encode: Features) -> Latent:
    _log("texture_flow")
    rng = np.random.default_rng(p.seed)
    z = rng.normal(size=(4, 8, 8)).astype(np.float32)
    for _ in range(p.steps):
        z = z + 0.01 * p.cfg_scale * (encode.tokens[:4, None, None] - z)
    return Latent(z)


@dataclass(frozen=True)
class DecodeP:
    res: int = param(16, "texture resolution")


def ae_decode(p: DecodeP, *, texture_flow: Latent) -> Image:
    _log("ae_decode")
    z = texture_flow.z
    rep = np.kron(z[:3], np.ones((p.res // 8, p.res // 8), np.float32))
    return Image(np.clip((np.tanh(rep) * 0.5 + 0.5) * 255, 0, 255).astype(np.uint8).transpose(1, 2, 0).copy())


@dataclass(frozen=True)
class StrandP:
    min_density: float = param(0.5, "cells below this density are dropped")


def strand_rebuild(p: StrandP, *, geometry: Mesh, fur: FurMaps) -> Curves:
    _log("strand_rebuild")
    keep = fur.density >= p.min_density
    roots = geometry.vertices[: int(keep.sum()) % len(geometry.vertices)]
    pts = fur.offsets[keep][: len(roots)] + roots[:, None, :]
    return Curves(pts.astype(np.float32), roots)


@dataclass(frozen=True)
class UsdP:
    up_axis: str = param("Y", "up axis of the exported layer")


def usd_export(p: UsdP, *, geometry: Mesh, ae_decode: Image, strand_rebuild: Curves, ctx) -> DirectoryArtifact:
    _log("usd_export")
    import OpenImageIO as oiio

    v = geometry.vertices
    lines = ["#usda 1.0", f'( upAxis = "{p.up_axis}" )', f"# vertices {len(v)} strands {len(strand_rebuild.points)}"]
    lines += [f"# {x:.6f} {y:.6f} {z:.6f}" for x, y, z in v[:4]]
    (ctx.scratch / "asset.usda").write_text("\n".join(lines) + "\n")
    out = oiio.ImageOutput.create(str(ctx.scratch / "texture.png"))
    rgb = ae_decode.rgb
    out.open(str(ctx.scratch / "texture.png"), oiio.ImageSpec(rgb.shape[1], rgb.shape[0], 3, "uint8"))
    out.write_image(rgb)
    out.close()
    return DirectoryArtifact(ctx.scratch, {"usd": "asset.usda", "texture": "texture.png"})


DECLS = [
    declare(stage="encode", implementation="toy_encode", version="1", code=MOD, fn=encode),
    declare(stage="geometry", implementation="toy_geometry", version="1", code=MOD, fn=geometry),
    declare(stage="fur", implementation="toy_fur", version="1", code=MOD, fn=fur),
    declare(stage="texture_flow", implementation="toy_flow", version="1", code=MOD, fn=texture_flow),
    declare(stage="ae_decode", implementation="toy_decode", version="1", code=MOD, fn=ae_decode),
    declare(stage="strand_rebuild", implementation="toy_strands", version="1", code=MOD, fn=strand_rebuild),
    declare(stage="usd_export", implementation="toy_usd", version="1", code=MOD, fn=usd_export),
]


def toy_registry() -> Registry:
    reg = Registry()
    for d in DECLS:
        reg.add(d)
    return reg


def toy_pipeline() -> dict:
    """The pipeline.yaml data of the toy DAG (same shape as the real one)."""
    return {"version": 1, "stages": {
        "encode": {"implementation": "toy_encode", "inputs": ["image"], "params": {"dim": 16}},
        "geometry": {"implementation": "toy_geometry", "inputs": ["encode"]},
        "fur": {"implementation": "toy_fur", "inputs": ["encode"]},
        "texture_flow": {"implementation": "toy_flow", "inputs": ["encode"],
                         "params": {"steps": 50, "cfg_scale": 3.0, "seed": 0}},
        "ae_decode": {"implementation": "toy_decode", "inputs": ["texture_flow"]},
        "strand_rebuild": {"implementation": "toy_strands", "inputs": ["geometry", "fur"]},
        "usd_export": {"implementation": "toy_usd", "inputs": ["geometry", "ae_decode", "strand_rebuild"]},
    }}
