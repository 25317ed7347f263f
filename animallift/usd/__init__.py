"""USD export (usd-core), per ../shared/notes/usd-dcc.md.

asset.write_asset      the whole animal → .usdc/.usda/.usdz, atomically, texture beside the layer
frame                  canonical frame → USD frame (the one conversion)
skel / mesh / material / curves   one writer per job; validate.validate_asset: UsdValidation + UsdSkel checks
toy.toy_animal         a small synthetic skinned animal for tests and benchmarks
"""
