# The paper's configuration (../shared/PAPER.md): DINOv2 ViT-S/14, 256 px input, 8 x 64^2 latent <-> 1024^2
# texture, 512^2 fur grid with S = 64 (63 offsets). Needs a GPU for training and a local DINOv2 checkpoint:
# set encoder.weights to dinov2_vits14_pretrain.pth (torch-hub / facebookresearch) or a timm checkpoint.
schema_version: 1
image_size: 256
encoder:
  name: dinov2_vits14
  input_size: 252          # 256 is not a multiple of 14: the photo is resized to 252 (18 x 18 patch tokens)
  dim: 384
  weights: null            # REQUIRED: path of a local DINOv2 ViT-S/14 checkpoint
  trainable_blocks: 2      # last two blocks + final norm train at 0.1x lr
  lr_scale: 0.1
  intermediate_layers: [3, 7]
  intermediate_grid: 16    # 2 x 256 = 512 intermediate tokens
color:
  enabled: true
  bins: 16
  quantiles: [0.05, 0.25, 0.5, 0.75, 0.95]
  hidden: 256
geometry:
  blocks: 2
  heads: 6
  score_hidden: 256
  hidden: 1024
  dropout: 0.1
fur:
  enabled: true
  grid: 512
  strand_points: 64
  blocks: 2
  heads: 6
  channels: [256, 192, 128, 96, 64]   # 18x18 tokens -> 16^2 -> 5 x2 stages -> 512^2
  init_offset_scale_m: 0.01
  flow_matching: false
autoencoder:
  resolution: 1024
  latent_channels: 8
  channels: [32, 64, 128, 256, 256]   # 16x compression; the paper gives no widths (perf-facts AE-M)
  res_blocks: 1
flow:
  mode: flow
  channels: [64, 128, 256]           # the paper gives no widths ("paper-like" row of perf-facts)
  res_blocks: 2
  heads: 4
  time_dim: 128
  cfg_dropout: 0.10
  cfg_scale: 3.0
  steps: 50
  self_attention: true
loss:
  w_mesh: 10.0
  w_fur: 1.0
  w_tex: 1.0
  geometric_regularisation: true
  fur_fg_weight: 2.0
train:
  lr: 1.0e-4
  warmup_steps: 1000
  ae_steps: 60000
  joint_steps: 100000
  batch_size: 16
