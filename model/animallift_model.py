"""The AnimalLift network: shared encoder + color token -> geometry head, fur head, texture flow + autoencoder.

    m = build_model(cfg, template)          template: any object with .vertices [N,3], .faces [F,3], .digest
    enc = m.encode(images)                  images [B,3,R,R] float RGB in [0,1] -> EncoderOutput
    m.predict_geometry(enc)                 -> vertices [B,N,3] metres, canonical frame (V_mean + dV)
    m.predict_fur(enc)                      -> offsets [B,Hf,Wf,S-1,3] metres (root-relative, canonical), density [B,Hf,Wf]
    m.sample_texture_latent(enc, steps, cfg_scale, seed, descriptor=) -> z [B,C,h,w] (descriptor [B,35]: the coat
                                            descriptor, for a flow trained with flow.descriptor)
    m.decode_texture(z)                     -> texture [B,3,Ht,Wt] in [0,1]
    m.losses(batch, phase)                  -> dict of scalar tensors incl. "total" (see `losses`)
    m.set_phase(phase); m.param_groups(phase, lr)   which parameters train, and at which learning rate
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from animallift.errors import AnimalLiftError

from . import flow as fm
from .color import DESCRIPTOR_FEATURES, ColorEncoder, descriptor_features
from .config import ModelConfig
from .encoders import EncoderOutput
from .flow_unet import FlowUNet
from .fur_head import FurHead, fur_to_map, split_fur_map
from .geometry_head import GeometryHead
from .losses import MeshTopology, ae_loss, fur_loss, mesh_loss, uv_weight
from .registry import build_encoder
from .texture_ae import TextureAutoencoder

PHASES = ("ae", "joint")


@dataclass
class TemplateArrays:
    """The template arrays the model needs (a CanonicalTemplate fits too): vertices float32 [N,3] metres
    (canonical mean shape), faces int64 [F,3], digest str (topology digest)."""
    vertices: np.ndarray
    faces: np.ndarray
    digest: str


class AnimalLiftModel(nn.Module):
    def __init__(self, cfg: ModelConfig, template):
        super().__init__()
        self.cfg = cfg
        self.template_digest = str(template.digest)
        verts = torch.as_tensor(np.asarray(template.vertices, dtype=np.float32))
        d = cfg.encoder.dim
        self.encoder = build_encoder(cfg.encoder)
        self.color = (ColorEncoder(d, cfg.color.bins, cfg.color.quantiles, cfg.color.hidden)
                      if cfg.color.enabled else None)
        g = cfg.geometry
        self.geometry = GeometryHead(d, verts, g.blocks, g.heads, g.mlp_ratio, g.score_hidden, g.hidden, g.dropout,
                                     len(g.species))
        self.topology = MeshTopology(np.asarray(template.faces), verts.shape[0])
        self.register_buffer("template_vertices", verts.clone(), persistent=False)
        f = cfg.fur
        self.fur = None
        self.fur_flow = None
        self.fur_channels = 3 * (f.strand_points - 1) + 1
        if f.enabled and not f.flow_matching:
            self.fur = FurHead(d, f.grid, f.strand_points, f.channels, f.blocks, f.heads, f.init_offset_scale_m,
                               f.density_scale, f.mean_prior)
        elif f.enabled:
            self.fur_flow = FlowUNet(self.fur_channels, d, f.flow_channels, cfg.flow.res_blocks, cfg.flow.heads,
                                     cfg.flow.time_dim, cfg.flow.groups, cfg.flow.self_attention)
        a = cfg.autoencoder
        self.ae = TextureAutoencoder(a.resolution, a.latent_channels, a.channels, a.res_blocks)
        fl = cfg.flow
        self.flow = FlowUNet(a.latent_channels, d, fl.channels, fl.res_blocks, fl.heads, fl.time_dim, fl.groups,
                             fl.self_attention, cond_dim=DESCRIPTOR_FEATURES if fl.descriptor else 0,
                             scale_shift=fl.descriptor)

    # -- inference ------------------------------------------------------------------------------
    def encode(self, images: torch.Tensor) -> EncoderOutput:
        """images [B,3,R,R] float RGB in [0,1] -> EncoderOutput(tokens [B,L,D], intermediate [B,Li,D], color)."""
        tokens, inter = self.encoder(images)
        color = self.color(images) if self.color is not None else None
        return EncoderOutput(tokens, inter, color)

    def predict_geometry(self, enc: EncoderOutput, species_probs: dict[str, torch.Tensor] | None = None
                         ) -> torch.Tensor:
        """-> vertices [B,N,3] float32, metres, canonical frame (zero pose).

        ``species_probs`` {name: [B]} (e.g. the recognizer's) mixes the species mean shapes instead of the head's
        own classifier; species the head does not know are left out (the rest renormalised). Ignored by a head
        without a species prior."""
        names = list(self.cfg.geometry.species)
        if species_probs is None or not names:
            return self.geometry(enc.tokens)[0]
        p = torch.stack([species_probs.get(n, torch.zeros(enc.tokens.shape[0])) for n in names], dim=1).float()
        p = p / p.sum(dim=1, keepdim=True).clamp_min(1e-8)
        dv, _ = self.geometry.offsets_and_logits(enc.tokens, p)
        return self.geometry.mean_vertices[None] + dv

    def predict_species(self, enc: EncoderOutput) -> dict[str, torch.Tensor] | None:
        """Species probabilities {name: [B]} of the geometry head's species prior (None without one)."""
        names = list(self.cfg.geometry.species)
        if not names:
            return None
        _, logits = self.geometry.offsets_and_logits(enc.tokens)
        p = logits.softmax(-1)
        return {name: p[:, i] for i, name in enumerate(names)}

    def predict_fur(self, enc: EncoderOutput, seed: int = 0) -> tuple[torch.Tensor, torch.Tensor]:
        """-> (offsets [B,Hf,Wf,S-1,3] metres, root-relative, canonical frame; density [B,Hf,Wf] >= 0)."""
        if self.fur is not None:
            return self.fur(enc.tokens)
        if self.fur_flow is None:
            raise AnimalLiftError("this model has no fur head (config fur.enabled: false); skip the fur stage")
        g = self.cfg.fur.grid
        raw = fm.sample(self.fur_flow, enc.context(), (self.fur_channels, g, g), self.cfg.flow.steps, 1.0, seed)
        return split_fur_map(raw, self.cfg.fur.strand_points, self.cfg.loss.fur_unit_m, density_softplus=False)

    def flow_context(self, enc: EncoderOutput) -> torch.Tensor:
        """The texture flow's context C [B,Lc,D] of cfg.flow.context ("all": EncoderOutput.context(); "final":
        the colour token and the final tokens)."""
        if self.cfg.flow.context == "all":
            return enc.context()
        if self.cfg.flow.context != "final":
            raise AnimalLiftError(f"flow.context is {self.cfg.flow.context!r}; use all or final")
        return torch.cat(([enc.color] if enc.color is not None else []) + [enc.tokens], dim=1)

    @property
    def texture_needs_descriptor(self) -> bool:
        """True when the texture flow is conditioned on the coat descriptor (cfg.flow.descriptor)."""
        return bool(self.cfg.flow.descriptor)

    def flow_condition(self, descriptor: torch.Tensor | None, batch: int) -> torch.Tensor | None:
        """The texture flow's conditioning vector [B,36] from coat descriptors [B,35] (None for a flow without
        one); AnimalLiftError when the flow needs descriptors and none are given."""
        if not self.cfg.flow.descriptor:
            return None
        if descriptor is None:
            raise AnimalLiftError("this texture flow is conditioned on the coat descriptor (flow.descriptor: true) "
                                  "and none was given: sample it with the photo's animal_descriptor "
                                  "(animallift.photo.coat_colour), train it with `pipeline train-texture`")
        cond = descriptor_features(descriptor)
        if cond.shape[0] != batch:
            raise AnimalLiftError(f"{cond.shape[0]} coat descriptors for {batch} photos")
        return cond

    def texture_flow_loss(self, ctx: torch.Tensor, z0: torch.Tensor, uv_mask: torch.Tensor,
                          descriptor: torch.Tensor | None = None,
                          generator: torch.Generator | None = None) -> torch.Tensor:
        """The texture term: flow-matching (or regression) MSE on the AE latent z0 [B,C,h,w] for context ctx,
        UV-foreground weighted; shared by the joint phase and `pipeline train-texture` (cached context/latents)."""
        w = uv_weight(uv_mask, z0.shape[-1], self.cfg.loss.flow_fg_weight)
        cond = self.flow_condition(descriptor, z0.shape[0])
        if self.cfg.flow.mode == "regression":
            return fm.weighted_mse(self._regress_latent(ctx, cond), z0, w)
        return fm.flow_matching_loss(self.flow, z0, ctx, w, self.cfg.flow.cfg_dropout, generator, cond)

    @torch.no_grad()
    def sample_texture_latent(self, enc: EncoderOutput, steps: int | None = None, cfg_scale: float | None = None,
                              seed: int = 0, sampler: str = "euler",
                              descriptor: torch.Tensor | None = None) -> torch.Tensor:
        """-> z [B,C,h,w]: flow sampling from noise (seeded; ``sampler`` euler | heun | midpoint), CFG batched; or
        one regression pass. ``descriptor`` [B,35]: the photos' coat descriptors (needed by a flow trained with
        flow.descriptor)."""
        return self.sample_latent_from_context(self.flow_context(enc), steps, cfg_scale, seed, sampler, descriptor)

    @torch.no_grad()
    def sample_latent_from_context(self, ctx: torch.Tensor, steps: int | None = None,
                                   cfg_scale: float | None = None, seed: int = 0, sampler: str = "euler",
                                   descriptor: torch.Tensor | None = None) -> torch.Tensor:
        """:meth:`sample_texture_latent` on a context C [B,Lc,D] (EncoderOutput.context(), e.g. cached)."""
        cond = self.flow_condition(descriptor, ctx.shape[0])
        n = self.ae.latent_size
        shape = (self.ae.latent_channels, n, n)
        if self.cfg.flow.mode == "regression":
            return self._regress_latent(ctx, cond)
        scale = self.cfg.flow.cfg_scale if cfg_scale is None else float(cfg_scale)
        if self.cfg.flow.cfg_dropout == 0.0:
            scale = 1.0  # trained without context dropout: the unconditional branch means nothing
        return fm.sample(self.flow, ctx, shape, steps or self.cfg.flow.steps, scale, seed, sampler, cond)

    def _regress_latent(self, ctx: torch.Tensor, cond: torch.Tensor | None = None) -> torch.Tensor:
        """Ablation "w/o flow matching": the same UNet maps (zeros, t=0, C) straight to z0."""
        n = self.ae.latent_size
        z = torch.zeros(ctx.shape[0], self.ae.latent_channels, n, n, device=ctx.device, dtype=ctx.dtype)
        t = torch.zeros(ctx.shape[0], device=ctx.device, dtype=ctx.dtype)
        return self.flow(z, t, ctx) if cond is None else self.flow(z, t, ctx, cond=cond)

    def decode_texture(self, z: torch.Tensor) -> torch.Tensor:
        """z [B,C,h,w] -> texture [B,3,Ht,Wt] float RGB in [0,1] (UV convention of docs/contracts.md)."""
        return self.ae.decode(z)

    def encode_texture(self, texture: torch.Tensor) -> torch.Tensor:
        """texture [B,3,Ht,Wt] in [0,1] -> z [B,C,h,w]."""
        return self.ae.encode(texture)

    # -- training ------------------------------------------------------------------------------
    def losses(self, batch: dict[str, torch.Tensor], phase: str = "joint",
               generator: torch.Generator | None = None) -> dict[str, torch.Tensor]:
        """Training losses of one batch -> dict of scalar tensors, always with "total".

        batch (float32 unless noted; B samples):
          image        [B,3,R,R] RGB in [0,1]                          (joint)
          vertices     [B,N,3] canonical target mesh, metres           (joint)
          texture      [B,3,Ht,Wt] UV texture in [0,1]                 (ae, joint)
          uv_mask      [1|B,1,Ht,Wt] bool/float UV occupancy           (ae, joint)
          fur_offsets  [B,Hf,Wf,S-1,3] metres; fur_density [B,Hf,Wf]; fur_mask [B,Hf,Wf] bool  (joint, if fur)
        phase "ae": {"ae_recon", "ae_latent", "ae", "total" = ae}.
        phase "joint": mesh terms {"vert", "edge", "lap", "reg", "mesh"}, fur terms {"fur_offsets",
          "fur_density", "fur"} (or {"fur_flow", "fur"}), texture {"tex"} (flow MSE or latent regression MSE;
          left out for a coat-descriptor flow when the batch has no "coat_descriptor" [B,35]: that flow trains
          with `pipeline train-texture`), "total" = w_mesh mesh + w_fur fur + w_tex tex (10, 1, 1). The AE is used frozen (no grad) to get z0.
        `generator` seeds the flow noise, t and CFG dropout (None: torch's global RNG)."""
        L = self.cfg.loss
        if phase == "ae":
            recon, z = self.ae(batch["texture"])
            out = ae_loss(recon, batch["texture"], z, batch["uv_mask"], L.ae_fg_weight, L.ae_latent_l2)
            out["total"] = out["ae"]
            return out
        if phase != "joint":
            raise AnimalLiftError(f"unknown training phase '{phase}'; use one of {', '.join(PHASES)}")
        enc = self.encode(batch["image"])
        out = self.head_losses(enc.tokens, batch)
        total = out.pop("total")
        ctx = enc.context()
        if self.fur_flow is not None:
            target = fur_to_map(batch["fur_offsets"], batch["fur_density"], L.fur_unit_m)
            w = 1.0 + (L.fur_fg_weight - 1.0) * batch["fur_mask"].float()[:, None]
            out["fur_flow"] = fm.flow_matching_loss(self.fur_flow, target, ctx, w, 0.0, generator)
            out["fur"] = out["fur_flow"]
            total = total + L.w_fur * out["fur"]
        if self.texture_needs_descriptor and batch.get("coat_descriptor") is None:
            # a coat-descriptor flow trains afterwards on cached features (`pipeline train-texture`): the joint
            # phase then trains the encoder and the heads only
            out["total"] = total
            return out
        with torch.no_grad():
            z0 = self.ae.encode(batch["texture"])
        out["tex"] = self.texture_flow_loss(self.flow_context(enc), z0, batch["uv_mask"],
                                            batch.get("coat_descriptor"), generator)
        out["total"] = total + L.w_tex * out["tex"]
        return out

    def head_losses(self, tokens: torch.Tensor, batch: dict[str, torch.Tensor],
                    heads: tuple[str, ...] = ("geometry", "fur")) -> dict[str, torch.Tensor]:
        """Losses of the regression heads on final tokens [B,L,D]: the mesh terms, the fur-head terms (when the
        model has a fur head, not a fur flow), "species_ce" (species prior, when batch has "species" int64 [B]
        in the order of cfg.geometry.species) and "total" = w_mesh mesh + w_fur fur + species_weight species_ce. Shared by the joint phase
        and head training on cached tokens (animallift/train/heads.py), so both optimise the same objective."""
        L = self.cfg.loss
        total = tokens.new_zeros(())
        out: dict[str, torch.Tensor] = {}
        if "geometry" in heads:
            out, total = self._geometry_losses(tokens, batch)
        if self.fur is not None and "fur" in heads:
            off, dens = self.fur(tokens)
            out.update(fur_loss(off, dens, batch["fur_offsets"], batch["fur_density"], batch["fur_mask"],
                                L.fur_fg_weight, L.fur_density_weight, L.fur_unit_m))
            total = total + L.w_fur * out["fur"]
        out["total"] = total
        return out

    def _geometry_losses(self, tokens: torch.Tensor, batch: dict[str, torch.Tensor]):
        L = self.cfg.loss
        dv, logits = self.geometry.offsets_and_logits(tokens)
        verts = self.geometry.mean_vertices[None] + dv
        out = mesh_loss(verts, batch["vertices"], dv, self.template_vertices, self.topology, L.lambda_edge,
                        L.lambda_lap, L.lambda_reg, L.geometric_regularisation, L.lambda_shape)
        total = L.w_mesh * out["mesh"]
        if logits is not None and "species" in batch and L.species_weight > 0:
            out["species_ce"] = torch.nn.functional.cross_entropy(logits, batch["species"])
            total = total + L.species_weight * out["species_ce"]
        return out, total

    def set_phase(self, phase: str) -> None:
        """requires_grad for one training phase: "ae" trains only the autoencoder; "joint" trains everything
        except the AE and the frozen encoder blocks."""
        if phase not in PHASES:
            raise AnimalLiftError(f"unknown training phase '{phase}'; use one of {', '.join(PHASES)}")
        for p in self.parameters():
            p.requires_grad_(phase == "joint")
        for p in self.ae.parameters():
            p.requires_grad_(phase == "ae")
        if phase == "joint":
            self.encoder.freeze()
            for name in ("cls_token", "pos_embed", "reg_token"):
                p = getattr(self.encoder.backbone, name, None)
                if isinstance(p, nn.Parameter):
                    p.requires_grad_(False)

    def param_groups(self, phase: str, lr: float) -> list[dict]:
        """Optimizer parameter groups for `phase` (calls set_phase): [{"name", "params", "lr"}]. In "joint" the
        unfrozen backbone blocks get lr * cfg.encoder.lr_scale (paper 0.1x)."""
        self.set_phase(phase)
        if phase == "ae":
            return [{"name": "ae", "params": list(self.ae.parameters()), "lr": lr}]
        backbone = self.encoder.backbone_trainable_parameters()
        ids = {id(p) for p in backbone}
        rest = [p for p in self.parameters() if p.requires_grad and id(p) not in ids]
        groups = [{"name": "heads", "params": rest, "lr": lr}]
        if backbone:
            groups.append({"name": "encoder_backbone", "params": backbone, "lr": lr * self.cfg.encoder.lr_scale})
        return groups

    @torch.no_grad()
    def predict(self, images: torch.Tensor, steps: int | None = None, cfg_scale: float | None = None,
                seed: int = 0, descriptor: torch.Tensor | None = None) -> dict[str, torch.Tensor]:
        """Everything for one batch of photos: vertices, fur offsets/density (if a fur head), z, texture."""
        enc = self.encode(images)
        out = {"vertices": self.predict_geometry(enc)}
        if self.fur is not None or self.fur_flow is not None:
            out["fur_offsets"], out["fur_density"] = self.predict_fur(enc, seed)
        out["latent"] = self.sample_texture_latent(enc, steps, cfg_scale, seed, descriptor=descriptor)
        out["texture"] = self.decode_texture(out["latent"])
        return out


def build_model(cfg: ModelConfig, template) -> AnimalLiftModel:
    """ModelConfig + template (vertices [N,3], faces [F,3], digest) -> AnimalLiftModel (train mode)."""
    return AnimalLiftModel(cfg, template)
