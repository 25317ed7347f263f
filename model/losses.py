"""Loss terms of the paper (mesh, fur, texture autoencoder); flow losses are in model/flow.py.

Units: vertices in metres (canonical frame); fur offsets in metres, compared in units of `unit_m`; textures RGB
in [0,1]. Every function returns a scalar float tensor.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn


def unique_edges(faces: np.ndarray | torch.Tensor) -> torch.Tensor:
    """faces [F,3] int -> undirected edges [E,2] int64, each once, sorted (i < j)."""
    f = torch.as_tensor(np.asarray(faces), dtype=torch.int64)
    e = torch.cat([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]], dim=0)
    e = torch.sort(e, dim=1).values
    return torch.unique(e, dim=0)


class MeshTopology(nn.Module):
    """Edges and the uniform Laplacian of the template, as non-persistent buffers (they follow the template
    topology, which a checkpoint guards by its digest).

    edges [E,2] int64; degree [N] float32. laplacian(V [B,N,3]) -> [B,N,3] = V_i - mean_{j in N(i)} V_j."""

    def __init__(self, faces: np.ndarray | torch.Tensor, num_vertices: int):
        super().__init__()
        edges = unique_edges(faces)
        deg = torch.zeros(num_vertices).index_add_(0, edges.reshape(-1), torch.ones(edges.numel()))
        self.register_buffer("edges", edges, persistent=False)
        self.register_buffer("degree", deg.clamp_min(1.0), persistent=False)

    def edge_lengths(self, v: torch.Tensor) -> torch.Tensor:
        """v [B,N,3] -> [B,E]."""
        return (v[:, self.edges[:, 0]] - v[:, self.edges[:, 1]]).norm(dim=-1)

    def laplacian(self, v: torch.Tensor) -> torch.Tensor:
        i, j = self.edges[:, 0], self.edges[:, 1]
        nsum = torch.zeros_like(v).index_add_(1, i, v[:, j]).index_add_(1, j, v[:, i])
        return v - nsum / self.degree[None, :, None]


def normalise_shape(v: torch.Tensor) -> torch.Tensor:
    """[B,N,3] -> the same meshes centred on their vertex mean and scaled to unit RMS radius."""
    c = v - v.mean(dim=1, keepdim=True)
    return c / c.pow(2).sum(-1).mean(-1).sqrt().clamp_min(1e-8)[:, None, None]


def mesh_loss(pred: torch.Tensor, target: torch.Tensor, offsets: torch.Tensor, template: torch.Tensor,
              topo: MeshTopology, lambda_edge: float, lambda_lap: float, lambda_reg: float,
              regularise: bool = True, lambda_shape: float = 0.0) -> dict[str, torch.Tensor]:
    """L_mesh = L_vert + le L_edge + ll L_lap + lr L_reg (+ ls L_shape when lambda_shape > 0, ours).

    pred, target [B,N,3] metres; offsets dV [B,N,3]; template V_template [N,3].
    L_vert: mean per-vertex L1 (|dx|+|dy|+|dz| averaged over vertices). L_edge: mean |len_pred - len_target| over
    template edges. L_lap: mean L1 between the uniform Laplacian coordinates of pred and of the template
    (keeps the template's local surface detail). L_reg: mean L1 of dV. L_shape: L_vert between the meshes normalised by
    `normalise_shape` (no unit: fractions of the RMS radius). regularise=False drops the last three."""
    out = {"vert": (pred - target).abs().sum(-1).mean()}
    if regularise:
        out["edge"] = (topo.edge_lengths(pred) - topo.edge_lengths(target)).abs().mean()
        out["lap"] = (topo.laplacian(pred) - topo.laplacian(template[None])).abs().sum(-1).mean()
        out["reg"] = offsets.abs().sum(-1).mean()
        out["mesh"] = out["vert"] + lambda_edge * out["edge"] + lambda_lap * out["lap"] + lambda_reg * out["reg"]
    else:
        out["mesh"] = out["vert"]
    if lambda_shape > 0:
        out["shape"] = (normalise_shape(pred) - normalise_shape(target)).abs().sum(-1).mean()
        out["mesh"] = out["mesh"] + lambda_shape * out["shape"]
    return out


def fur_loss(pred_offsets: torch.Tensor, pred_density: torch.Tensor, offsets: torch.Tensor,
             density: torch.Tensor, mask: torch.Tensor, fg_weight: float = 2.0, density_weight: float = 1.0,
             unit_m: float = 0.01) -> dict[str, torch.Tensor]:
    """L_fur = foreground-weighted masked L1 on offsets + density_weight * L1 on density.

    offsets [B,Hf,Wf,S-1,3] metres; density, mask [B,Hf,Wf]. Cells where mask is true weigh fg_weight, the
    others 1 (there the target is no fur: zero offsets, zero density). Offsets are compared in units of unit_m
    metres; the L1 is averaged over the S-1 points and summed over xyz."""
    w = 1.0 + (fg_weight - 1.0) * mask.float()  # [B,Hf,Wf]
    l1 = ((pred_offsets - offsets).abs() / unit_m).sum(-1).mean(-1)  # [B,Hf,Wf]
    off = (w * l1).sum() / w.sum()
    dens = (pred_density - density).abs().mean()
    return {"fur_offsets": off, "fur_density": dens, "fur": off + density_weight * dens}


def uv_weight(uv_mask: torch.Tensor, size: int, fg_weight: float) -> torch.Tensor:
    """UV mask [1|B,1,H,W] (bool or float) -> weights [1|B,1,size,size] = 1 + (fg-1) * coverage, coverage being
    the area-downsampled foreground fraction."""
    m = uv_mask.float()
    if m.ndim == 2:
        m = m[None, None]
    elif m.ndim == 3:
        m = m[:, None]
    if m.shape[-1] != size:
        m = F.adaptive_avg_pool2d(m, size)
    return 1.0 + (fg_weight - 1.0) * m


def ae_loss(recon: torch.Tensor, texture: torch.Tensor, z: torch.Tensor, uv_mask: torch.Tensor,
            fg_weight: float = 4.0, latent_l2: float = 1e-4) -> dict[str, torch.Tensor]:
    """L_ae = masked L1 reconstruction (UV-foreground texels weigh fg_weight, others 1) + latent_l2 * mean z^2.

    recon, texture [B,3,Ht,Wt]; z [B,C,h,w]; uv_mask [1|B,1,Ht,Wt]."""
    w = uv_weight(uv_mask, texture.shape[-1], fg_weight).expand(texture.shape[0], 1, *texture.shape[2:])
    rec = ((recon - texture).abs() * w).sum() / (w.sum() * 3.0)
    reg = z.pow(2).mean()
    return {"ae_recon": rec, "ae_latent": reg, "ae": rec + latent_l2 * reg}
