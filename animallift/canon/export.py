"""Write the canonical asset for people to look at: OBJ with UVs, USD, part-label map, UV layout, previews."""
from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from animallift.canon._io import atomic_savefig, atomic_write_bytes
from animallift.canon.parts import PART_NAMES


def obj_text(vertices: np.ndarray, faces: np.ndarray, uv: np.ndarray, uv_faces: np.ndarray, name="animal") -> str:
    """Wavefront OBJ with one UV set (1-based, ``f v/vt``)."""
    buf = io.StringIO()
    buf.write(f"# AnimalLift canonical quadruped\no {name}\n")
    np.savetxt(buf, vertices, fmt="v %.6f %.6f %.6f")
    np.savetxt(buf, uv, fmt="vt %.6f %.6f")
    f = np.empty((len(faces), 6), dtype=np.int64)
    f[:, 0::2] = faces + 1
    f[:, 1::2] = uv_faces + 1
    np.savetxt(buf, f, fmt="f %d/%d %d/%d %d/%d")
    return buf.getvalue()


def write_obj(path, vertices, faces, uv, uv_faces) -> None:
    atomic_write_bytes(path, obj_text(vertices, faces, uv, uv_faces).encode())


def part_colors() -> np.ndarray:
    """A fixed colour per part id, float [P,3]."""
    import matplotlib
    cm = matplotlib.colormaps["tab20"]
    return np.array([cm(i % 20)[:3] for i in range(len(PART_NAMES))])


def write_part_maps(out: Path, template, res: int) -> None:
    """part_labels.png (uint8 ids, 255 outside) + part_labels_preview.png (colours with a legend)."""
    from animallift.imaging import write_png
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = template.part_label_map(res)
    ids = np.where(labels < 0, 255, labels).astype(np.uint8)
    write_png(out / "part_labels.png", ids)
    rgb = np.ones((res, res, 3))
    inside = labels >= 0
    rgb[inside] = part_colors()[labels[inside]]
    fig, ax = plt.subplots(figsize=(9, 7))
    ax.imshow(rgb, extent=(0, 1, 0, 1))
    for i, name in enumerate(PART_NAMES):
        ax.plot([], [], "s", color=part_colors()[i], label=f"{i} {name}")
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8)
    ax.set_title("part-label map (UV space)")
    fig.tight_layout()
    atomic_savefig(fig, out / "part_labels_preview.png", dpi=100)
    plt.close(fig)


def write_uv_layout(out: Path, template) -> None:
    """uv_layout.png: every UV triangle, coloured by part, on the unit square."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    fig, ax = plt.subplots(figsize=(8, 8))
    ax.add_collection(PolyCollection(template.uv[template.uv_faces], facecolors=part_colors()[template.face_part],
                                     edgecolors="k", linewidths=0.08))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    ax.set_title("UV layout (one UV set shared by every instance)")
    atomic_savefig(fig, out / "uv_layout.png", dpi=110)
    plt.close(fig)


def template_report(template) -> dict:
    """Facts about the template that a person or a tool can check (JSON-serialisable)."""
    from animallift.canon.quality import uv_stats, triangle_quality
    return {
        "digest": template.digest,
        "frame": "+X forward, +Y left, +Z up, metres, paw soles at z=0",
        "vertices": template.num_vertices,
        "triangles": int(len(template.faces)),
        "uv_vertices": int(len(template.uv)),
        "joints": list(template.joint_names),
        "parents": [int(p) for p in template.parents],
        "shape_keys": list(template.shape_key_names),
        "parts": list(PART_NAMES),
        "uv": uv_stats(template),
        "triangles_quality": triangle_quality(template.vertices, template.faces),
    }


def write_report(out: Path, template) -> dict:
    rep = template_report(template)
    atomic_write_bytes(out / "template.json", json.dumps(rep, indent=2).encode())
    return rep
