# Per-species shape corrections fitted to real silhouettes (``silhouette_bases.yaml``, issue 22).
# Written by benchmarks/bench_base_fit.py --write; see RESULTS.md (issue 22).
species:
  bear:
    delta:
      belly_depth: 0.0926
      body_girth: -0.1139
      body_length: -0.0576
      chest_depth: -0.1419
      chest_width: 0.1304
      haunch_mass: -0.1636
      head_size: 0.0021
      hock: 0.0325
      leg_taper: -0.1612
      limb_length: -0.0454
      limb_thickness: 0.0498
      muzzle_length: 0.0971
      neck_length: 0.0617
      neck_raise: 0.1506
      neck_thickness: -0.05
      paw_size: 0.0347
      shoulder_mass: -0.003
      tail_thickness: 0.0117
      topline: 0.1235
      waist: -0.1177
    photos:
    - bear_wiki_blackbear.webp
    - bear_03_grizzly_standing_grass.jpg
    source: silhouette fit of 2 photos (benchmarks/bench_base_fit.py, figures 10, photos of /work/photos_collect/s11
      + devset dog_01, bear_03)
  cat:
    delta:
      belly_depth: -0.0431
      body_girth: 0.0265
      body_length: -0.0411
      chest_depth: 0.0229
      chest_width: 0.0616
      haunch_mass: 0.1697
      head_size: 0.0024
      hock: 0.0314
      leg_taper: -0.2052
      limb_length: 0.0245
      limb_thickness: 0.0469
      muzzle_length: 0.0086
      neck_length: -0.0015
      neck_raise: 0.0838
      neck_thickness: -0.0738
      paw_size: -0.0535
      shoulder_mass: 0.0505
      tail_thickness: 0.1976
      topline: -0.0814
      waist: -0.3467
    photos:
    - cat_chicago_domcat2.jpg
    - cat_commons_cat_on_snow.jpg
    source: silhouette fit of 2 photos (benchmarks/bench_base_fit.py, figures 10, photos of /work/photos_collect/s11
      + devset dog_01, bear_03)
  dog:
    delta:
      belly_depth: -0.2264
      body_girth: -0.0277
      body_length: 0.06
      chest_depth: -0.0479
      chest_width: 0.0266
      haunch_mass: -0.0168
      head_size: -0.0292
      hock: 0.1263
      leg_taper: 0.0505
      limb_length: -0.0436
      limb_thickness: 0.0407
      muzzle_length: 0.0034
      neck_length: -0.1542
      neck_raise: -0.0622
      neck_thickness: -0.0186
      paw_size: -0.0049
      shoulder_mass: 0.1828
      tail_thickness: -0.0979
      topline: 0.1139
      waist: 0.0816
    photos:
    - dog_unsplash_rottweiler_seibel.jpg
    - dog_wiki_dog.webp
    - dog_01_rhodesian_ridgeback_standing_side.jpg
    source: silhouette fit of 3 photos (benchmarks/bench_base_fit.py, figures 10, photos of /work/photos_collect/s11
      + devset dog_01, bear_03)
  fox:
    delta:
      belly_depth: 0.1172
      body_girth: 0.0522
      body_length: -0.0224
      chest_depth: -0.1048
      chest_width: -0.0377
      haunch_mass: -0.3285
      head_size: -0.073
      hock: -0.0019
      leg_taper: -0.0405
      limb_length: -0.0176
      limb_thickness: 0.0216
      muzzle_length: 0.0188
      neck_length: -0.0483
      neck_raise: -0.0091
      neck_thickness: 0.0212
      paw_size: -0.04
      shoulder_mass: -0.0485
      tail_thickness: 0.1255
      topline: -0.051
      waist: -0.233
    photos:
    - fox_wiki_fox.webp
    - fox_chicago_grayfox3.jpg
    source: silhouette fit of 2 photos (benchmarks/bench_base_fit.py, figures 10, photos of /work/photos_collect/s11
      + devset dog_01, bear_03)
  lion:
    delta:
      belly_depth: 0.1749
      body_girth: -0.1333
      body_length: 0.0136
      chest_depth: 0.0176
      chest_width: 0.0897
      haunch_mass: -0.0555
      head_size: -0.0433
      hock: 0.1419
      leg_taper: 0.4102
      limb_length: 0.0519
      limb_thickness: 0.273
      muzzle_length: 0.0116
      neck_length: -0.0349
      neck_raise: -0.2691
      neck_thickness: -0.2071
      paw_size: -0.14
      shoulder_mass: -0.0172
      tail_thickness: 0.0749
      topline: -0.0971
      waist: -0.0552
    photos:
    - lion_gorongosa_trailcam3.jpg
    source: silhouette fit of 1 photos (benchmarks/bench_base_fit.py, figures 10, photos of /work/photos_collect/s11
      + devset dog_01, bear_03)
version: 1
