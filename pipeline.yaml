# AnimalLift pipeline: photo -> rigged, textured, furred USD asset.
# Each stage names its implementation (a registry name: animallift/stages/__init__.py), its inputs (other
# stages or `image`) and its params (fields of the implementation's params dataclass; omitted = default).
# Relative file params are relative to this file. Override any param per run with
#   pipeline run IMG --set texture_flow.cfg_scale=2.0
# The model stages share one network through the &model anchor; set `checkpoint` there (or pass --set for
# each model stage). With an empty checkpoint the network is randomly initialised from `config`.
version: 1

stages:
  encode:
    implementation: model_encode
    inputs: [image]
    params: &model
      checkpoint: animallift/weights/cpu   # the shipped CPU model (MODEL.md); "" = random init from config
      config: configs/cpu.yaml
      init_seed: 0

  geometry:
    implementation: model_geometry
    inputs: [encode]
    params: *model

  fur:
    implementation: model_fur
    inputs: [encode]
    params: {<<: *model, seed: 0}

  texture_flow:
    implementation: model_texture_flow
    inputs: [encode]
    params: {<<: *model, steps: 50, cfg_scale: 3.0, seed: 0}

  ae_decode:
    implementation: model_ae_decode
    inputs: [texture_flow]
    params: *model

  strand_rebuild:
    implementation: uv_strand_rebuild
    inputs: [geometry, fur]
    params: {root_width: 0.0006, tip_ratio: 0.1}

  usd_export:
    implementation: usd_skel_export
    inputs: [encode, geometry, ae_decode, strand_rebuild]
    params: {format: usdc, up_axis: Y}
