"""Typed configuration of the AnimalLift networks, losses and training schedule (yaml -> dataclasses).

`load_config(path)` reads a yaml file whose keys mirror these dataclasses; every unknown key is rejected with
its yaml path and a "did you mean" hint. Defaults are the CPU configuration (configs/cpu.yaml); the paper's
values are in configs/paper.yaml. Configs are stored as plain data (`config_to_dict`) with a schema version.
"""

from __future__ import annotations

import dataclasses
import difflib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from animallift.errors import AnimalLiftError
from animallift.typed_data import Reader

SCHEMA_VERSION = 1


class ConfigError(AnimalLiftError):
    """A model/training config file has an unknown key, a wrong type or an invalid value."""


@dataclass
class EncoderConfig:
    """Image encoder (shared by every head)."""
    name: str = "efficientnet_lite0"
    """Registered encoder: "efficientnet_lite0" (default, ImageNet weights from PyPI) or "dinov2_vits14" (paper)."""
    input_size: int = 256
    """Side (px) the image is resized to before the backbone (DINOv2 needs a multiple of 14: 252 or 266)."""
    dim: int = 384
    """Token width D of every token the encoder emits."""
    weights: str | None = "package"
    """efficientnet_lite0: "package" (bundled ImageNet weights) or null (random). dinov2: path of a local
    checkpoint (timm / torch-hub / facebookresearch key formats), or null to fail with a clear error."""
    allow_random_init: bool = False
    """Tests only: accept `weights: null` for dinov2 and start from random weights."""
    trainable_blocks: int = 2
    """How many of the last backbone blocks (ViT blocks / EfficientNet stages) train; the rest are frozen."""
    lr_scale: float = 0.1
    """Learning-rate multiplier of the trainable backbone blocks (paper: 1e-5 vs 1e-4)."""
    intermediate_layers: list[int] = field(default_factory=lambda: [3, 5])
    """1-based ViT blocks (paper: 3, 7) or EfficientNet stages (1..7) whose outputs become intermediate tokens."""
    intermediate_grid: int = 16
    """Each intermediate layer is pooled to grid x grid tokens (paper: 16 -> 2 x 256 = 512 tokens)."""


@dataclass
class ColorConfig:
    """Color token: differentiable per-channel RGB statistics -> 2-layer MLP -> one D token."""
    enabled: bool = True
    """Ablation "w/o color embedding" when false (the texture context then has no color token)."""
    bins: int = 16
    quantiles: list[float] = field(default_factory=lambda: [0.05, 0.25, 0.5, 0.75, 0.95])
    hidden: int = 256


@dataclass
class GeometryConfig:
    """Geometry head: token blocks -> attentive pooling -> MLP -> per-vertex offsets from the mean template."""
    blocks: int = 2
    heads: int = 6
    mlp_ratio: float = 4.0
    score_hidden: int = 256
    """Hidden width of the 2-layer attentive-pooling scoring MLP."""
    hidden: int = 1024
    """Width of the two hidden layers of the 3-layer output MLP."""
    dropout: float = 0.1
    species: list[str] = field(default_factory=list)
    """Species prior (ours; empty = the paper's head): a classifier over these species on the pooled feature
    mixes their mean shapes (stored offsets, set from the training split by `pipeline train-heads` / `train`),
    and the MLP adds the residual. The classifier is also reported (`predict_species`)."""


@dataclass
class FurConfig:
    """Fur head: token blocks -> sqrt(L) x sqrt(L) map -> UNet-style upsampling decoder -> offsets + density."""
    enabled: bool = True
    """Ablation "w/o fur prediction" when false (predict_fur raises, no fur loss)."""
    grid: int = 128
    """Fur UV grid side Hf = Wf (paper 512); must be divisible by 2**len(channels)."""
    strand_points: int = 16
    """S points per guide strand (root included) -> S-1 root-relative offsets (paper 64)."""
    blocks: int = 2
    heads: int = 6
    channels: list[int] = field(default_factory=lambda: [256, 192, 128, 96, 64])
    """Decoder widths, one upsampling (x2) stage each (paper: 256,192,128,96,64)."""
    init_offset_scale_m: float = 0.01
    """Initial value of the learned output scale (metres per unit of network output)."""
    density_scale: float = 1.0
    """Child strands per unit of (softplus) network output; set near the data's typical child count."""
    mean_prior: bool = False
    """Predict the fur map as a residual on a stored mean groom (offsets and density of the training set, set by
    `pipeline train-heads`): an untrained head outputs the mean groom, as the geometry head outputs the mean
    template. Costs a [grid,grid,S-1,3] buffer in the weights."""
    flow_matching: bool = False
    """Ablation "w/ flow matching on fur": the fur map is sampled by a conditional flow instead of regressed."""
    flow_channels: list[int] = field(default_factory=lambda: [32, 64, 128])
    """UNet widths of the fur flow (only used when flow_matching)."""


@dataclass
class AutoencoderConfig:
    """Texture autoencoder: RGB Ht x Wt <-> latent z [C, Ht/f, Wt/f], f = 2**(len(channels)-1)."""
    resolution: int = 512
    """Texture side Ht = Wt (paper 1024)."""
    latent_channels: int = 8
    channels: list[int] = field(default_factory=lambda: [16, 32, 64, 128, 128])
    """Widths from full resolution to the latent (mirrored in the decoder); 5 entries = 4 stride-2 stages = 16x."""
    res_blocks: int = 1
    """Residual blocks per stage."""


@dataclass
class FlowConfig:
    """Texture flow: UNet on the AE latent, conditioned on C = [color, intermediate, final] by cross-attention."""
    mode: str = "flow"
    """"flow" (paper) or "regression" (ablation "w/o flow matching": the UNet regresses z from C in one pass)."""
    channels: list[int] = field(default_factory=lambda: [32, 64, 128])
    """Widths of the symmetric down/up levels; attention at the two deepest levels and the middle."""
    res_blocks: int = 2
    """Residual blocks per level going down (one more per level going up, for the skip concat)."""
    heads: int = 4
    groups: int = 8
    """GroupNorm groups (gcd with each width is used, so narrow test nets work)."""
    time_dim: int = 128
    cfg_dropout: float = 0.10
    """Probability that a training sample's context is replaced by zeros (0 = ablation "w/o CFG")."""
    cfg_scale: float = 3.0
    steps: int = 50
    self_attention: bool = True
    context: str = "all"
    """What the flow's cross-attention reads: "all" = [color token, intermediate tokens, final tokens] (paper),
    "final" = [color token, final tokens] (the 8 x 8 grid: ~9x fewer keys, the CPU flow's choice once the coat
    descriptor carries the colours)."""
    descriptor: bool = False
    """Condition on the photo's coat descriptor (the animal's CIELAB palette and region colours) through
    adaptive group norm (FiLM of every ResBlock, next to the time embedding), dropped with the context for CFG.
    Trained by `pipeline train-texture`; the texture_flow stage then computes the descriptor under the
    recognizer's mask."""


@dataclass
class LossConfig:
    """Loss weights. L = w_mesh L_mesh + w_fur L_fur + w_tex L_tex; L_mesh = L_vert + le L_edge + ll L_lap + lr L_reg."""
    w_mesh: float = 10.0
    w_fur: float = 1.0
    w_tex: float = 1.0
    lambda_edge: float = 1.0
    lambda_lap: float = 1.0
    lambda_reg: float = 0.01
    lambda_shape: float = 0.0
    species_weight: float = 0.0
    """Weight of the species cross-entropy of the geometry head's species prior (needs batch["species"])."""
    """Weight of L_shape (ours; 0 = the paper's loss): the vertex L1 after each mesh is centred and scaled to unit
    RMS radius. A photo barely shows absolute size, and in metres the size error swamps the proportions that
    CD-L1 (unit box + similarity ICP) measures; this term rewards the proportions alone."""
    geometric_regularisation: bool = True
    """Ablation "w/o geometric regularisation" when false (edge, Laplacian and offset terms dropped)."""
    fur_fg_weight: float = 2.0
    fur_density_weight: float = 1.0
    fur_unit_m: float = 0.01
    """Offsets are compared in units of this many metres (0.01 = centimetres) so the L1 is O(1) (ours)."""
    ae_fg_weight: float = 4.0
    """Weight of UV-foreground texels in the AE reconstruction (background texels weigh 1)."""
    ae_latent_l2: float = 1e-4
    flow_fg_weight: float = 2.0


@dataclass
class AugmentConfig:
    """Image augmentation for the sim-to-real gap (applied by animallift.train)."""
    color_jitter: float = 0.2
    blur_p: float = 0.2
    noise_p: float = 0.2
    noise_sigma: float = 0.03
    jpeg_p: float = 0.2
    jpeg_quality_min: int = 20
    crop_p: float = 0.5
    crop_scale_min: float = 0.8
    occluder_p: float = 0.2


@dataclass
class TrainConfig:
    """Training schedule (phase 1: AE; phase 2: heads + flow jointly with the AE frozen)."""
    lr: float = 1e-4
    weight_decay: float = 0.01
    warmup_steps: int = 1000
    ae_steps: int = 60000
    joint_steps: int = 100000
    batch_size: int = 16
    grad_accum: int = 1
    grad_clip: float = 1.0
    ae_crop: int = 0
    """Stage 1 trains the (fully convolutional) AE on random square crops of this side (0: whole texture);
    the crop is cheap on a CPU and sees every texel equally often."""
    log_every: int = 50
    ckpt_every: int = 5000
    val_every: int = 5000
    num_workers: int = 0
    seed: int = 0
    augment: AugmentConfig = field(default_factory=AugmentConfig)


@dataclass
class ModelConfig:
    """Everything a model is built from, plus its training schedule."""
    schema_version: int = SCHEMA_VERSION
    image_size: int = 256
    """Side R of the (square) input photo the model is trained on."""
    encoder: EncoderConfig = field(default_factory=EncoderConfig)
    color: ColorConfig = field(default_factory=ColorConfig)
    geometry: GeometryConfig = field(default_factory=GeometryConfig)
    fur: FurConfig = field(default_factory=FurConfig)
    autoencoder: AutoencoderConfig = field(default_factory=AutoencoderConfig)
    flow: FlowConfig = field(default_factory=FlowConfig)
    loss: LossConfig = field(default_factory=LossConfig)
    train: TrainConfig = field(default_factory=TrainConfig)


def _unknown_key(where: str, key: str, names: list) -> str:
    path = f"{where}.{key}" if where else key
    close = difflib.get_close_matches(key, names, n=1)
    return f"unknown config key '{path}'" + (f"; did you mean '{close[0]}'?" if close else f"; known keys: {', '.join(names)}")


_READER = Reader(ConfigError, _unknown_key)
"""The config validator: :class:`animallift.typed_data.Reader` (shared with the pipeline's params)."""


def _from_dict(cls: type, data: Any, where: str) -> Any:
    return _READER.build(cls, data, where)


def validate_config(cfg: ModelConfig) -> ModelConfig:
    """Cross-field checks; raises ConfigError naming the field and the fix."""
    if cfg.schema_version != SCHEMA_VERSION:
        raise ConfigError(f"schema_version {cfg.schema_version} is not supported (expected {SCHEMA_VERSION})")
    _check_sizes(cfg)  # first: the checks below compute with the sizes (2 ** len(channels))
    if cfg.encoder.name not in ("efficientnet_lite0", "dinov2_vits14"):
        raise ConfigError(f"encoder.name '{cfg.encoder.name}' unknown; use efficientnet_lite0 or dinov2_vits14")
    if cfg.encoder.name == "dinov2_vits14" and cfg.encoder.input_size % 14:
        raise ConfigError(f"encoder.input_size {cfg.encoder.input_size} must be a multiple of 14 for DINOv2 (252 or 266)")
    if cfg.flow.mode not in ("flow", "regression"):
        raise ConfigError(f"flow.mode '{cfg.flow.mode}' unknown; use flow or regression")
    up = 2 ** len(cfg.fur.channels)
    if cfg.fur.grid % up:
        raise ConfigError(f"fur.grid {cfg.fur.grid} must be divisible by 2**len(fur.channels) = {up}")
    if cfg.fur.strand_points < 2:
        raise ConfigError("fur.strand_points must be >= 2 (root + at least one point)")
    if cfg.fur.mean_prior and cfg.fur.flow_matching:
        raise ConfigError("fur.mean_prior applies to the regression fur head; set fur.flow_matching: false or "
                          "fur.mean_prior: false")
    down = 2 ** (len(cfg.autoencoder.channels) - 1)
    if cfg.autoencoder.resolution % down:
        raise ConfigError(f"autoencoder.resolution {cfg.autoencoder.resolution} must be divisible by {down}")
    latent = cfg.autoencoder.resolution // down
    if latent % 2 ** (len(cfg.flow.channels) - 1):
        raise ConfigError(f"latent side {latent} must be divisible by 2**(len(flow.channels)-1)")
    if cfg.encoder.dim % cfg.geometry.heads or cfg.encoder.dim % cfg.fur.heads:
        raise ConfigError("encoder.dim must be divisible by geometry.heads and fur.heads")
    if not 0.0 <= cfg.flow.cfg_dropout < 1.0:
        raise ConfigError("flow.cfg_dropout must be in [0, 1)")
    return cfg


ARCH_SECTIONS = ("encoder", "color", "geometry", "fur", "autoencoder", "flow")
"""Config sections that size the network: bounded before anything is allocated (a crafted checkpoint config
asked for 116-360 GB)."""
SIZE_CAPS = {"blocks": 32, "heads": 32, "res_blocks": 16, "trainable_blocks": 64, "strand_points": 256,
             "grid": 1024, "resolution": 2048, "input_size": 1036, "intermediate_grid": 64, "steps": 10000,
             "groups": 64, "latent_channels": 64, "bins": 256}
"""Upper bound of each named size (about 2-4x the paper's configuration); any other int of those sections and
each element of a list of ints: at most :data:`MAX_WIDTH`; lists at most :data:`MAX_LIST` long."""
MAX_WIDTH = 4096
MAX_LIST = 8


def _check_sizes(cfg: ModelConfig) -> None:
    for section in ARCH_SECTIONS:
        sub = getattr(cfg, section)
        for f in dataclasses.fields(sub):
            value, cap = getattr(sub, f.name), SIZE_CAPS.get(f.name, MAX_WIDTH)
            where = f"{section}.{f.name}"
            if isinstance(value, bool):
                continue
            if isinstance(value, int) and not 0 <= value <= cap:
                raise ConfigError(f"{where} = {value} is outside 0..{cap}; a network of that size does not fit "
                                  f"in memory (the paper's config is well inside), so use a real config")
            if isinstance(value, list) and value and all(isinstance(v, int) and not isinstance(v, bool)
                                                          for v in value):
                if len(value) > MAX_LIST or not all(0 <= v <= MAX_WIDTH for v in value):
                    raise ConfigError(f"{where} = {value[:MAX_LIST + 1]}... has more than {MAX_LIST} entries or "
                                      f"one outside 0..{MAX_WIDTH}; use a real config")


def config_from_dict(data: dict) -> ModelConfig:
    """Plain dict (yaml/json) -> validated ModelConfig; unknown keys raise ConfigError."""
    return validate_config(_from_dict(ModelConfig, data or {}, ""))


def config_to_dict(cfg: ModelConfig) -> dict:
    """ModelConfig -> plain JSON-able dict (inverse of config_from_dict)."""
    return dataclasses.asdict(cfg)


def load_config(path: str | Path) -> ModelConfig:
    """Read a yaml config (e.g. configs/cpu.yaml); keys left out take the dataclass defaults."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {path} not found; pass one of configs/{{paper,cpu,tiny}}.yaml")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise ConfigError(f"config file {path} is not valid yaml: {e}".splitlines()[0]) from e
    try:
        return config_from_dict(data or {})
    except ConfigError as e:
        raise ConfigError(f"{path}: {e}") from None
