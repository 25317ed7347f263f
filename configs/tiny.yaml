# Tests only: every module at toy size (64 px input, 32^2 texture, 16^2 fur grid, S = 4). Runs in seconds on CPU.
schema_version: 1
image_size: 64
encoder:
  name: efficientnet_lite0
  input_size: 64           # 2 x 2 final tokens
  dim: 32
  weights: package
  trainable_blocks: 2
  intermediate_layers: [3, 5]
  intermediate_grid: 2     # 2 x 4 = 8 intermediate tokens
color:
  enabled: true
  hidden: 32
geometry:
  blocks: 1
  heads: 2
  mlp_ratio: 2.0
  score_hidden: 16
  hidden: 64
  dropout: 0.0
fur:
  enabled: true
  grid: 16
  strand_points: 4
  blocks: 1
  heads: 2
  channels: [16, 8]        # 2x2 tokens -> 4^2 -> 2 x2 stages -> 16^2
  flow_channels: [8, 16]
autoencoder:
  resolution: 32
  latent_channels: 4
  channels: [8, 16, 16]    # 4x compression -> 4 x 8^2 latent
  res_blocks: 1
flow:
  mode: flow
  channels: [8, 16]
  res_blocks: 1
  heads: 2
  groups: 4
  time_dim: 16
  cfg_dropout: 0.10
  cfg_scale: 3.0
  steps: 4
train:
  lr: 1.0e-3
  warmup_steps: 5
  ae_steps: 50
  joint_steps: 50
  batch_size: 2
  log_every: 5
  ckpt_every: 25
  val_every: 25
