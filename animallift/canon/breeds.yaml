# Breed knowledge table: one entry per ImageNet-1k class of the six template species (dogs 151-268, wolves
# 269-272, foxes 277-280, domestic cats 281-285, lion 291, bears 294-297), plus a few non-ImageNet breeds of the
# earlier preset table (imagenet: null). Loaded and validated by animallift/canon/breeds.py (unknown keys are
# rejected, ranges checked); animallift.canon.morphology maps `morphology` to shape-key coefficients.
#
# morphology (real units, typical adult, sexes averaged):
#   shoulder_height_m  height at the withers, metres
#   body_length_m      point of shoulder to point of buttock, metres (not head-and-body length)
#   leg_fraction       elbow height / shoulder height
#   head_length_m      occiput to nose tip, metres
#   muzzle_ratio       muzzle length (stop to nose tip) / skull length (occiput to stop)
#   skull_width        widest head breadth / head length (cephalic index / 100)
#   ear_type           erect | semi-erect | drop | rose | button | round
#   ear_size           ear length (base to tip) / head length
#   tail_length_m      tail root to tip, metres (docked tails: the docked length)
#   tail_carriage      curled | sickle | straight | bushy | docked | short
#   build              slender | lean | medium | sturdy | stocky | massive
#   mass_kg            body mass, kg
# coat: length hairless | smooth | short | medium | long | wire | curly;
#       pattern solid | bicolour | tricolour | tan_points | saddle | sable | mask | brindle | merle | piebald |
#       ticked | spotted | tuxedo | grizzle | tabby | points | agouti;
#       colours: typical colours, most common first (name + sRGB in [0,1]).
# source: the document behind each figure group — height (shoulder_height_m), mass (mass_kg), proportions
#   (body_length_m, leg_fraction, head_length_m, muzzle_ratio, skull_width, ear_size, tail_length_m), form
#   (ear_type, tail_carriage, build) and coat. Standards are cited by name (AKC = American Kennel Club, FCI =
#   Fédération Cynologique Internationale, KC = The Kennel Club, ANKC = Australian National Kennel Council,
#   CFA = Cat Fanciers' Association); size figures are mid-range values of the cited standard's range.
#   "estimate" marks figures written from general knowledge of the breed or species, not read from a document
#   (written without internet access; proportions of most dogs are group-typical estimates).
version: 1
breeds:
- id: chihuahua
  name: "Chihuahua"
  wordnet: "Chihuahua"
  synset: n02085620
  imagenet: [151]
  species: dog
  morphology: {shoulder_height_m: 0.18, body_length_m: 0.189, leg_fraction: 0.5, head_length_m: 0.099, muzzle_ratio: 0.45, skull_width: 0.78, ear_type: erect, ear_size: 0.65, tail_length_m: 0.132, tail_carriage: sickle, build: slender, mass_kg: 2.0}
  coat: {length: short, pattern: solid, colours: [{name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: cream, srgb: [0.93, 0.87, 0.74]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "estimate", mass: "AKC breed standard: Chihuahua (not to exceed 6 lb)", proportions: "estimate (toy group proportions)", form: "AKC breed standard: Chihuahua", coat: "AKC breed standard: Chihuahua"}
- id: japanese_spaniel
  name: "Japanese spaniel"
  wordnet: "Japanese spaniel"
  synset: n02085782
  imagenet: [152]
  species: dog
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.275, leg_fraction: 0.42, head_length_m: 0.09, muzzle_ratio: 0.2, skull_width: 0.85, ear_type: drop, ear_size: 0.35, tail_length_m: 0.124, tail_carriage: curled, build: sturdy, mass_kg: 3.5}
  coat: {length: long, pattern: bicolour, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "AKC breed standard: Japanese Chin (8-11 in)", mass: "estimate", proportions: "estimate (toy brachy group proportions)", form: "AKC breed standard: Japanese Chin", coat: "AKC breed standard: Japanese Chin"}
- id: maltese_dog
  name: "Maltese dog"
  wordnet: "Maltese dog, Maltese terrier, Maltese"
  synset: n02085936
  imagenet: [153]
  species: dog
  morphology: {shoulder_height_m: 0.23, body_length_m: 0.242, leg_fraction: 0.5, head_length_m: 0.11, muzzle_ratio: 0.55, skull_width: 0.68, ear_type: drop, ear_size: 0.45, tail_length_m: 0.169, tail_carriage: curled, build: slender, mass_kg: 3.0}
  coat: {length: long, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "estimate", mass: "AKC breed standard: Maltese (under 7 lb)", proportions: "estimate (toy group proportions)", form: "AKC breed standard: Maltese", coat: "AKC breed standard: Maltese"}
- id: pekinese
  name: "Pekinese"
  wordnet: "Pekinese, Pekingese, Peke"
  synset: n02086079
  imagenet: [154]
  species: dog
  morphology: {shoulder_height_m: 0.2, body_length_m: 0.27, leg_fraction: 0.35, head_length_m: 0.072, muzzle_ratio: 0.2, skull_width: 0.85, ear_type: drop, ear_size: 0.35, tail_length_m: 0.122, tail_carriage: curled, build: sturdy, mass_kg: 5.0}
  coat: {length: long, pattern: mask, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "estimate", mass: "AKC breed standard: Pekingese (not to exceed 14 lb)", proportions: "estimate (toy brachy group proportions)", form: "AKC breed standard: Pekingese", coat: "AKC breed standard: Pekingese"}
- id: shih_tzu
  name: "Shih-Tzu"
  wordnet: "Shih-Tzu"
  synset: n02086240
  imagenet: [155]
  species: dog
  morphology: {shoulder_height_m: 0.26, body_length_m: 0.312, leg_fraction: 0.42, head_length_m: 0.0936, muzzle_ratio: 0.3, skull_width: 0.85, ear_type: drop, ear_size: 0.35, tail_length_m: 0.14, tail_carriage: curled, build: sturdy, mass_kg: 6.0}
  coat: {length: long, pattern: bicolour, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: gold, srgb: [0.85, 0.64, 0.36]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Shih Tzu (9-10.5 in)", mass: "AKC breed standard: Shih Tzu (9-16 lb)", proportions: "estimate (toy brachy group proportions)", form: "AKC breed standard: Shih Tzu", coat: "AKC breed standard: Shih Tzu"}
- id: blenheim_spaniel
  name: "Blenheim spaniel"
  wordnet: "Blenheim spaniel"
  synset: n02086646
  imagenet: [156]
  species: dog
  morphology: {shoulder_height_m: 0.31, body_length_m: 0.326, leg_fraction: 0.5, head_length_m: 0.149, muzzle_ratio: 0.55, skull_width: 0.68, ear_type: drop, ear_size: 0.6, tail_length_m: 0.228, tail_carriage: straight, build: slender, mass_kg: 7.0}
  coat: {length: long, pattern: bicolour, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "AKC breed standard: Cavalier King Charles Spaniel (12-13 in)", mass: "AKC breed standard: Cavalier King Charles Spaniel (13-18 lb)", proportions: "estimate (toy group proportions)", form: "AKC breed standard: Cavalier King Charles Spaniel", coat: "AKC breed standard: Cavalier King Charles Spaniel"}
- id: papillon
  name: "papillon"
  wordnet: "papillon"
  synset: n02086910
  imagenet: [157]
  species: dog
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.263, leg_fraction: 0.5, head_length_m: 0.12, muzzle_ratio: 0.6, skull_width: 0.68, ear_type: erect, ear_size: 0.75, tail_length_m: 0.184, tail_carriage: curled, build: slender, mass_kg: 3.5}
  coat: {length: long, pattern: bicolour, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: sable, srgb: [0.58, 0.40, 0.22]}]}
  source: {height: "AKC breed standard: Papillon (8-11 in)", mass: "estimate", proportions: "estimate (toy group proportions)", form: "AKC breed standard: Papillon", coat: "AKC breed standard: Papillon"}
- id: toy_terrier
  name: "toy terrier"
  wordnet: "toy terrier"
  synset: n02087046
  imagenet: [158]
  species: dog
  morphology: {shoulder_height_m: 0.28, body_length_m: 0.294, leg_fraction: 0.5, head_length_m: 0.134, muzzle_ratio: 0.6, skull_width: 0.68, ear_type: erect, ear_size: 0.55, tail_length_m: 0.206, tail_carriage: straight, build: slender, mass_kg: 3.5}
  coat: {length: smooth, pattern: tan_points, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "KC breed standard: English Toy Terrier (Black and Tan) (25-30 cm)", mass: "estimate", proportions: "estimate (toy group proportions)", form: "KC breed standard: English Toy Terrier (Black and Tan)", coat: "KC breed standard: English Toy Terrier (Black and Tan)"}
- id: rhodesian_ridgeback
  name: "Rhodesian ridgeback"
  wordnet: "Rhodesian ridgeback"
  synset: n02087394
  imagenet: [159]
  species: dog
  morphology: {shoulder_height_m: 0.65, body_length_m: 0.683, leg_fraction: 0.54, head_length_m: 0.273, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: drop, ear_size: 0.45, tail_length_m: 0.41, tail_carriage: sickle, build: medium, mass_kg: 35.0}
  coat: {length: smooth, pattern: solid, colours: [{name: wheaten, srgb: [0.86, 0.74, 0.52]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "AKC breed standard: Rhodesian Ridgeback (24-27 in)", mass: "AKC breed standard: Rhodesian Ridgeback (70-85 lb)", proportions: "estimate (pointer group proportions)", form: "AKC breed standard: Rhodesian Ridgeback", coat: "AKC breed standard: Rhodesian Ridgeback"}
- id: afghan_hound
  name: "Afghan hound"
  wordnet: "Afghan hound, Afghan"
  synset: n02088094
  imagenet: [160]
  species: dog
  morphology: {shoulder_height_m: 0.69, body_length_m: 0.69, leg_fraction: 0.58, head_length_m: 0.276, muzzle_ratio: 1.2, skull_width: 0.42, ear_type: drop, ear_size: 0.55, tail_length_m: 0.621, tail_carriage: curled, build: slender, mass_kg: 25.0}
  coat: {length: long, pattern: mask, colours: [{name: cream, srgb: [0.93, 0.87, 0.74]}, {name: gold, srgb: [0.85, 0.64, 0.36]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "AKC breed standard: Afghan Hound (25-27 in)", mass: "AKC breed standard: Afghan Hound (50-60 lb)", proportions: "estimate (sighthound group proportions)", form: "AKC breed standard: Afghan Hound", coat: "AKC breed standard: Afghan Hound"}
- id: basset
  name: "basset"
  wordnet: "basset, basset hound"
  synset: n02088238
  imagenet: [161]
  species: dog
  morphology: {shoulder_height_m: 0.35, body_length_m: 0.665, leg_fraction: 0.32, head_length_m: 0.193, muzzle_ratio: 1.0, skull_width: 0.5, ear_type: drop, ear_size: 0.85, tail_length_m: 0.366, tail_carriage: sickle, build: sturdy, mass_kg: 26.0}
  coat: {length: short, pattern: tricolour, colours: [{name: tan, srgb: [0.72, 0.45, 0.22]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Basset Hound (not more than 14 in)", mass: "estimate", proportions: "estimate (short hound group proportions)", form: "AKC breed standard: Basset Hound", coat: "AKC breed standard: Basset Hound"}
- id: beagle
  name: "beagle"
  wordnet: "beagle"
  synset: n02088364
  imagenet: [162]
  species: dog
  morphology: {shoulder_height_m: 0.37, body_length_m: 0.389, leg_fraction: 0.5, head_length_m: 0.167, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.55, tail_length_m: 0.253, tail_carriage: sickle, build: medium, mass_kg: 11.0}
  coat: {length: short, pattern: tricolour, colours: [{name: tan, srgb: [0.72, 0.45, 0.22]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "FCI-Standard N° 161: Beagle (33-40 cm)", mass: "estimate", proportions: "estimate (scenthound group proportions)", form: "FCI-Standard N° 161: Beagle", coat: "FCI-Standard N° 161: Beagle"}
- id: bloodhound
  name: "bloodhound"
  wordnet: "bloodhound, sleuthhound"
  synset: n02088466
  imagenet: [163]
  species: dog
  morphology: {shoulder_height_m: 0.64, body_length_m: 0.704, leg_fraction: 0.5, head_length_m: 0.288, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.85, tail_length_m: 0.458, tail_carriage: sickle, build: sturdy, mass_kg: 45.0}
  coat: {length: short, pattern: saddle, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: liver, srgb: [0.40, 0.22, 0.14]}]}
  source: {height: "AKC breed standard: Bloodhound (23-27 in)", mass: "AKC breed standard: Bloodhound (80-110 lb)", proportions: "estimate (scenthound group proportions)", form: "AKC breed standard: Bloodhound", coat: "AKC breed standard: Bloodhound"}
- id: bluetick
  name: "bluetick"
  wordnet: "bluetick"
  synset: n02088632
  imagenet: [164]
  species: dog
  morphology: {shoulder_height_m: 0.61, body_length_m: 0.671, leg_fraction: 0.5, head_length_m: 0.275, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.7, tail_length_m: 0.436, tail_carriage: sickle, build: medium, mass_kg: 30.0}
  coat: {length: short, pattern: ticked, colours: [{name: blue, srgb: [0.44, 0.46, 0.49]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Bluetick Coonhound (21-27 in)", mass: "estimate", proportions: "estimate (scenthound group proportions)", form: "AKC breed standard: Bluetick Coonhound", coat: "AKC breed standard: Bluetick Coonhound"}
- id: black_and_tan_coonhound
  name: "black-and-tan coonhound"
  wordnet: "black-and-tan coonhound"
  synset: n02089078
  imagenet: [165]
  species: dog
  morphology: {shoulder_height_m: 0.63, body_length_m: 0.693, leg_fraction: 0.5, head_length_m: 0.284, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.8, tail_length_m: 0.45, tail_carriage: sickle, build: medium, mass_kg: 32.0}
  coat: {length: short, pattern: tan_points, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "AKC breed standard: Black and Tan Coonhound (23-27 in)", mass: "estimate", proportions: "estimate (scenthound group proportions)", form: "AKC breed standard: Black and Tan Coonhound", coat: "AKC breed standard: Black and Tan Coonhound"}
- id: walker_hound
  name: "Walker hound"
  wordnet: "Walker hound, Walker foxhound"
  synset: n02089867
  imagenet: [166]
  species: dog
  morphology: {shoulder_height_m: 0.6, body_length_m: 0.66, leg_fraction: 0.5, head_length_m: 0.27, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.6, tail_length_m: 0.429, tail_carriage: sickle, build: medium, mass_kg: 27.0}
  coat: {length: short, pattern: tricolour, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "AKC breed standard: Treeing Walker Coonhound (20-27 in)", mass: "estimate", proportions: "estimate (scenthound group proportions)", form: "AKC breed standard: Treeing Walker Coonhound", coat: "AKC breed standard: Treeing Walker Coonhound"}
- id: english_foxhound
  name: "English foxhound"
  wordnet: "English foxhound"
  synset: n02089973
  imagenet: [167]
  species: dog
  morphology: {shoulder_height_m: 0.61, body_length_m: 0.671, leg_fraction: 0.5, head_length_m: 0.275, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.5, tail_length_m: 0.436, tail_carriage: sickle, build: sturdy, mass_kg: 32.0}
  coat: {length: short, pattern: tricolour, colours: [{name: tan, srgb: [0.72, 0.45, 0.22]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "estimate", mass: "estimate", proportions: "estimate (scenthound group proportions)", form: "AKC breed standard: English Foxhound", coat: "AKC breed standard: English Foxhound"}
- id: redbone
  name: "redbone"
  wordnet: "redbone"
  synset: n02090379
  imagenet: [168]
  species: dog
  morphology: {shoulder_height_m: 0.6, body_length_m: 0.66, leg_fraction: 0.5, head_length_m: 0.27, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.6, tail_length_m: 0.429, tail_carriage: sickle, build: medium, mass_kg: 28.0}
  coat: {length: short, pattern: solid, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "AKC breed standard: Redbone Coonhound (21-27 in)", mass: "estimate", proportions: "estimate (scenthound group proportions)", form: "AKC breed standard: Redbone Coonhound", coat: "AKC breed standard: Redbone Coonhound"}
- id: borzoi
  name: "borzoi"
  wordnet: "borzoi, Russian wolfhound"
  synset: n02090622
  imagenet: [169]
  species: dog
  morphology: {shoulder_height_m: 0.76, body_length_m: 0.76, leg_fraction: 0.58, head_length_m: 0.304, muzzle_ratio: 1.35, skull_width: 0.38, ear_type: rose, ear_size: 0.3, tail_length_m: 0.684, tail_carriage: sickle, build: slender, mass_kg: 38.0}
  coat: {length: long, pattern: piebald, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: gold, srgb: [0.85, 0.64, 0.36]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Borzoi (at least 26-28 in; typical adult estimate)", mass: "estimate", proportions: "estimate (sighthound group proportions)", form: "AKC breed standard: Borzoi", coat: "AKC breed standard: Borzoi"}
- id: irish_wolfhound
  name: "Irish wolfhound"
  wordnet: "Irish wolfhound"
  synset: n02090721
  imagenet: [170]
  species: dog
  morphology: {shoulder_height_m: 0.84, body_length_m: 0.84, leg_fraction: 0.58, head_length_m: 0.336, muzzle_ratio: 1.05, skull_width: 0.42, ear_type: rose, ear_size: 0.3, tail_length_m: 0.756, tail_carriage: sickle, build: lean, mass_kg: 60.0}
  coat: {length: wire, pattern: solid, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: wheaten, srgb: [0.86, 0.74, 0.52]}]}
  source: {height: "AKC breed standard: Irish Wolfhound (minimum 30-32 in; typical adult estimate)", mass: "AKC breed standard: Irish Wolfhound (minimum 105-120 lb; typical adult estimate)", proportions: "estimate (sighthound group proportions)", form: "AKC breed standard: Irish Wolfhound", coat: "AKC breed standard: Irish Wolfhound"}
- id: italian_greyhound
  name: "Italian greyhound"
  wordnet: "Italian greyhound"
  synset: n02091032
  imagenet: [171]
  species: dog
  morphology: {shoulder_height_m: 0.35, body_length_m: 0.35, leg_fraction: 0.58, head_length_m: 0.14, muzzle_ratio: 1.2, skull_width: 0.42, ear_type: rose, ear_size: 0.3, tail_length_m: 0.315, tail_carriage: straight, build: slender, mass_kg: 4.5}
  coat: {length: smooth, pattern: solid, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Italian Greyhound (13-15 in)", mass: "AKC breed standard: Italian Greyhound (7-14 lb)", proportions: "estimate (sighthound group proportions)", form: "AKC breed standard: Italian Greyhound", coat: "AKC breed standard: Italian Greyhound"}
- id: whippet
  name: "whippet"
  wordnet: "whippet"
  synset: n02091134
  imagenet: [172]
  species: dog
  morphology: {shoulder_height_m: 0.5, body_length_m: 0.5, leg_fraction: 0.58, head_length_m: 0.2, muzzle_ratio: 1.2, skull_width: 0.42, ear_type: rose, ear_size: 0.3, tail_length_m: 0.45, tail_carriage: sickle, build: slender, mass_kg: 13.0}
  coat: {length: smooth, pattern: solid, colours: [{name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Whippet (18-22 in)", mass: "estimate", proportions: "estimate (sighthound group proportions)", form: "AKC breed standard: Whippet", coat: "AKC breed standard: Whippet"}
- id: ibizan_hound
  name: "Ibizan hound"
  wordnet: "Ibizan hound, Ibizan Podenco"
  synset: n02091244
  imagenet: [173]
  species: dog
  morphology: {shoulder_height_m: 0.66, body_length_m: 0.66, leg_fraction: 0.58, head_length_m: 0.264, muzzle_ratio: 1.2, skull_width: 0.42, ear_type: erect, ear_size: 0.6, tail_length_m: 0.594, tail_carriage: sickle, build: slender, mass_kg: 22.0}
  coat: {length: smooth, pattern: piebald, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Ibizan Hound (22.5-27.5 in)", mass: "AKC breed standard: Ibizan Hound (45-50 lb)", proportions: "estimate (sighthound group proportions)", form: "AKC breed standard: Ibizan Hound", coat: "AKC breed standard: Ibizan Hound"}
- id: norwegian_elkhound
  name: "Norwegian elkhound"
  wordnet: "Norwegian elkhound, elkhound"
  synset: n02091467
  imagenet: [174]
  species: dog
  morphology: {shoulder_height_m: 0.51, body_length_m: 0.51, leg_fraction: 0.5, head_length_m: 0.204, muzzle_ratio: 0.8, skull_width: 0.58, ear_type: erect, ear_size: 0.35, tail_length_m: 0.281, tail_carriage: curled, build: sturdy, mass_kg: 23.0}
  coat: {length: medium, pattern: saddle, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}, {name: silver, srgb: [0.76, 0.76, 0.74]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Norwegian Elkhound (19.5-20.5 in)", mass: "AKC breed standard: Norwegian Elkhound (48-55 lb)", proportions: "estimate (spitz group proportions)", form: "AKC breed standard: Norwegian Elkhound", coat: "AKC breed standard: Norwegian Elkhound"}
- id: otterhound
  name: "otterhound"
  wordnet: "otterhound, otter hound"
  synset: n02091635
  imagenet: [175]
  species: dog
  morphology: {shoulder_height_m: 0.64, body_length_m: 0.704, leg_fraction: 0.5, head_length_m: 0.288, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.7, tail_length_m: 0.458, tail_carriage: sickle, build: sturdy, mass_kg: 45.0}
  coat: {length: wire, pattern: grizzle, colours: [{name: grizzle, srgb: [0.50, 0.46, 0.42]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "AKC breed standard: Otterhound (24-27 in)", mass: "AKC breed standard: Otterhound (80-115 lb)", proportions: "estimate (scenthound group proportions)", form: "AKC breed standard: Otterhound", coat: "AKC breed standard: Otterhound"}
- id: saluki
  name: "Saluki"
  wordnet: "Saluki, gazelle hound"
  synset: n02091831
  imagenet: [176]
  species: dog
  morphology: {shoulder_height_m: 0.64, body_length_m: 0.64, leg_fraction: 0.58, head_length_m: 0.256, muzzle_ratio: 1.2, skull_width: 0.42, ear_type: drop, ear_size: 0.5, tail_length_m: 0.576, tail_carriage: sickle, build: slender, mass_kg: 22.0}
  coat: {length: short, pattern: solid, colours: [{name: cream, srgb: [0.93, 0.87, 0.74]}, {name: gold, srgb: [0.85, 0.64, 0.36]}, {name: red, srgb: [0.70, 0.36, 0.15]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Saluki (23-28 in)", mass: "estimate", proportions: "estimate (sighthound group proportions)", form: "AKC breed standard: Saluki", coat: "AKC breed standard: Saluki"}
- id: scottish_deerhound
  name: "Scottish deerhound"
  wordnet: "Scottish deerhound, deerhound"
  synset: n02092002
  imagenet: [177]
  species: dog
  morphology: {shoulder_height_m: 0.76, body_length_m: 0.76, leg_fraction: 0.58, head_length_m: 0.304, muzzle_ratio: 1.2, skull_width: 0.42, ear_type: rose, ear_size: 0.3, tail_length_m: 0.684, tail_carriage: sickle, build: slender, mass_kg: 40.0}
  coat: {length: wire, pattern: solid, colours: [{name: blue, srgb: [0.44, 0.46, 0.49]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}]}
  source: {height: "AKC breed standard: Scottish Deerhound (28-32 in)", mass: "AKC breed standard: Scottish Deerhound (75-110 lb)", proportions: "estimate (sighthound group proportions)", form: "AKC breed standard: Scottish Deerhound", coat: "AKC breed standard: Scottish Deerhound"}
- id: weimaraner
  name: "Weimaraner"
  wordnet: "Weimaraner"
  synset: n02092339
  imagenet: [178]
  species: dog
  morphology: {shoulder_height_m: 0.63, body_length_m: 0.662, leg_fraction: 0.54, head_length_m: 0.265, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: drop, ear_size: 0.45, tail_length_m: 0.165, tail_carriage: docked, build: lean, mass_kg: 32.0}
  coat: {length: smooth, pattern: solid, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}]}
  source: {height: "AKC breed standard: Weimaraner (23-27 in)", mass: "estimate", proportions: "estimate (pointer group proportions)", form: "AKC breed standard: Weimaraner", coat: "AKC breed standard: Weimaraner"}
- id: staffordshire_bullterrier
  name: "Staffordshire bullterrier"
  wordnet: "Staffordshire bullterrier, Staffordshire bull terrier"
  synset: n02093256
  imagenet: [179]
  species: dog
  morphology: {shoulder_height_m: 0.38, body_length_m: 0.399, leg_fraction: 0.48, head_length_m: 0.16, muzzle_ratio: 0.55, skull_width: 0.68, ear_type: rose, ear_size: 0.3, tail_length_m: 0.2, tail_carriage: straight, build: stocky, mass_kg: 15.0}
  coat: {length: smooth, pattern: brindle, colours: [{name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: red, srgb: [0.70, 0.36, 0.15]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Staffordshire Bull Terrier (14-16 in)", mass: "AKC breed standard: Staffordshire Bull Terrier (24-38 lb)", proportions: "estimate (bull group proportions)", form: "AKC breed standard: Staffordshire Bull Terrier", coat: "AKC breed standard: Staffordshire Bull Terrier"}
- id: american_staffordshire_terrier
  name: "American Staffordshire terrier"
  wordnet: "American Staffordshire terrier, Staffordshire terrier, American pit bull terrier, pit bull terrier"
  synset: n02093428
  imagenet: [180]
  species: dog
  morphology: {shoulder_height_m: 0.46, body_length_m: 0.483, leg_fraction: 0.48, head_length_m: 0.193, muzzle_ratio: 0.55, skull_width: 0.68, ear_type: rose, ear_size: 0.3, tail_length_m: 0.242, tail_carriage: straight, build: stocky, mass_kg: 27.0}
  coat: {length: smooth, pattern: piebald, colours: [{name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: American Staffordshire Terrier (17-19 in)", mass: "estimate", proportions: "estimate (bull group proportions)", form: "AKC breed standard: American Staffordshire Terrier", coat: "AKC breed standard: American Staffordshire Terrier"}
- id: bedlington_terrier
  name: "Bedlington terrier"
  wordnet: "Bedlington terrier"
  synset: n02093647
  imagenet: [181]
  species: dog
  morphology: {shoulder_height_m: 0.41, body_length_m: 0.389, leg_fraction: 0.55, head_length_m: 0.172, muzzle_ratio: 1.1, skull_width: 0.4, ear_type: drop, ear_size: 0.45, tail_length_m: 0.214, tail_carriage: sickle, build: lean, mass_kg: 9.5}
  coat: {length: curly, pattern: solid, colours: [{name: blue, srgb: [0.44, 0.46, 0.49]}, {name: liver, srgb: [0.40, 0.22, 0.14]}, {name: sand, srgb: [0.90, 0.76, 0.56]}]}
  source: {height: "AKC breed standard: Bedlington Terrier (15.5-16.5 in)", mass: "AKC breed standard: Bedlington Terrier (17-23 lb)", proportions: "estimate (terrier group proportions)", form: "AKC breed standard: Bedlington Terrier", coat: "AKC breed standard: Bedlington Terrier"}
- id: border_terrier
  name: "Border terrier"
  wordnet: "Border terrier"
  synset: n02093754
  imagenet: [182]
  species: dog
  morphology: {shoulder_height_m: 0.33, body_length_m: 0.33, leg_fraction: 0.52, head_length_m: 0.139, muzzle_ratio: 0.7, skull_width: 0.55, ear_type: button, ear_size: 0.3, tail_length_m: 0.132, tail_carriage: straight, build: lean, mass_kg: 6.0}
  coat: {length: wire, pattern: grizzle, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: grizzle, srgb: [0.50, 0.46, 0.42]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: wheaten, srgb: [0.86, 0.74, 0.52]}]}
  source: {height: "estimate", mass: "AKC breed standard: Border Terrier (11.5-15.5 lb)", proportions: "estimate (terrier group proportions)", form: "AKC breed standard: Border Terrier", coat: "AKC breed standard: Border Terrier"}
- id: kerry_blue_terrier
  name: "Kerry blue terrier"
  wordnet: "Kerry blue terrier"
  synset: n02093859
  imagenet: [183]
  species: dog
  morphology: {shoulder_height_m: 0.47, body_length_m: 0.47, leg_fraction: 0.52, head_length_m: 0.197, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: button, ear_size: 0.3, tail_length_m: 0.0564, tail_carriage: docked, build: lean, mass_kg: 16.0}
  coat: {length: curly, pattern: solid, colours: [{name: blue, srgb: [0.44, 0.46, 0.49]}, {name: slate, srgb: [0.30, 0.30, 0.32]}]}
  source: {height: "AKC breed standard: Kerry Blue Terrier (17.5-19.5 in)", mass: "AKC breed standard: Kerry Blue Terrier (33-40 lb)", proportions: "estimate (terrier group proportions)", form: "AKC breed standard: Kerry Blue Terrier", coat: "AKC breed standard: Kerry Blue Terrier"}
- id: irish_terrier
  name: "Irish terrier"
  wordnet: "Irish terrier"
  synset: n02093991
  imagenet: [184]
  species: dog
  morphology: {shoulder_height_m: 0.46, body_length_m: 0.46, leg_fraction: 0.52, head_length_m: 0.193, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: button, ear_size: 0.3, tail_length_m: 0.0552, tail_carriage: docked, build: lean, mass_kg: 12.0}
  coat: {length: wire, pattern: solid, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: wheaten, srgb: [0.86, 0.74, 0.52]}]}
  source: {height: "estimate", mass: "AKC breed standard: Irish Terrier (25-27 lb)", proportions: "estimate (terrier group proportions)", form: "AKC breed standard: Irish Terrier", coat: "AKC breed standard: Irish Terrier"}
- id: norfolk_terrier
  name: "Norfolk terrier"
  wordnet: "Norfolk terrier"
  synset: n02094114
  imagenet: [185]
  species: dog
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.338, leg_fraction: 0.38, head_length_m: 0.12, muzzle_ratio: 0.8, skull_width: 0.55, ear_type: drop, ear_size: 0.35, tail_length_m: 0.0405, tail_carriage: docked, build: sturdy, mass_kg: 5.3}
  coat: {length: wire, pattern: solid, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: wheaten, srgb: [0.86, 0.74, 0.52]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: grizzle, srgb: [0.50, 0.46, 0.42]}]}
  source: {height: "AKC breed standard: Norfolk Terrier (9-10 in)", mass: "AKC breed standard: Norfolk Terrier (11-12 lb)", proportions: "estimate (short terrier group proportions)", form: "AKC breed standard: Norfolk Terrier", coat: "AKC breed standard: Norfolk Terrier"}
- id: norwich_terrier
  name: "Norwich terrier"
  wordnet: "Norwich terrier"
  synset: n02094258
  imagenet: [186]
  species: dog
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.338, leg_fraction: 0.38, head_length_m: 0.12, muzzle_ratio: 0.8, skull_width: 0.55, ear_type: erect, ear_size: 0.35, tail_length_m: 0.0405, tail_carriage: docked, build: sturdy, mass_kg: 5.4}
  coat: {length: wire, pattern: solid, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: wheaten, srgb: [0.86, 0.74, 0.52]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: grizzle, srgb: [0.50, 0.46, 0.42]}]}
  source: {height: "AKC breed standard: Norwich Terrier (not to exceed 10 in)", mass: "AKC breed standard: Norwich Terrier (about 12 lb)", proportions: "estimate (short terrier group proportions)", form: "AKC breed standard: Norwich Terrier", coat: "AKC breed standard: Norwich Terrier"}
- id: yorkshire_terrier
  name: "Yorkshire terrier"
  wordnet: "Yorkshire terrier"
  synset: n02094433
  imagenet: [187]
  species: dog
  morphology: {shoulder_height_m: 0.2, body_length_m: 0.21, leg_fraction: 0.5, head_length_m: 0.096, muzzle_ratio: 0.6, skull_width: 0.68, ear_type: erect, ear_size: 0.4, tail_length_m: 0.0252, tail_carriage: docked, build: slender, mass_kg: 3.0}
  coat: {length: long, pattern: tan_points, colours: [{name: blue, srgb: [0.44, 0.46, 0.49]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "estimate", mass: "AKC breed standard: Yorkshire Terrier (not to exceed 7 lb)", proportions: "estimate (toy group proportions)", form: "AKC breed standard: Yorkshire Terrier", coat: "AKC breed standard: Yorkshire Terrier"}
- id: wire_haired_fox_terrier
  name: "wire-haired fox terrier"
  wordnet: "wire-haired fox terrier"
  synset: n02095314
  imagenet: [188]
  species: dog
  morphology: {shoulder_height_m: 0.39, body_length_m: 0.39, leg_fraction: 0.52, head_length_m: 0.164, muzzle_ratio: 1.0, skull_width: 0.38, ear_type: button, ear_size: 0.3, tail_length_m: 0.0468, tail_carriage: docked, build: lean, mass_kg: 8.0}
  coat: {length: wire, pattern: tricolour, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Wire Fox Terrier (not exceeding 15.5 in)", mass: "AKC breed standard: Wire Fox Terrier (about 18 lb)", proportions: "estimate (terrier group proportions)", form: "AKC breed standard: Wire Fox Terrier", coat: "AKC breed standard: Wire Fox Terrier"}
- id: lakeland_terrier
  name: "Lakeland terrier"
  wordnet: "Lakeland terrier"
  synset: n02095570
  imagenet: [189]
  species: dog
  morphology: {shoulder_height_m: 0.36, body_length_m: 0.36, leg_fraction: 0.52, head_length_m: 0.151, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: button, ear_size: 0.3, tail_length_m: 0.0432, tail_carriage: docked, build: lean, mass_kg: 7.5}
  coat: {length: wire, pattern: saddle, colours: [{name: wheaten, srgb: [0.86, 0.74, 0.52]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: red, srgb: [0.70, 0.36, 0.15]}, {name: blue, srgb: [0.44, 0.46, 0.49]}]}
  source: {height: "AKC breed standard: Lakeland Terrier (13.5-14.5 in)", mass: "AKC breed standard: Lakeland Terrier (about 17 lb)", proportions: "estimate (terrier group proportions)", form: "AKC breed standard: Lakeland Terrier", coat: "AKC breed standard: Lakeland Terrier"}
- id: sealyham_terrier
  name: "Sealyham terrier"
  wordnet: "Sealyham terrier, Sealyham"
  synset: n02095889
  imagenet: [190]
  species: dog
  morphology: {shoulder_height_m: 0.27, body_length_m: 0.365, leg_fraction: 0.38, head_length_m: 0.13, muzzle_ratio: 0.8, skull_width: 0.55, ear_type: drop, ear_size: 0.35, tail_length_m: 0.0437, tail_carriage: docked, build: sturdy, mass_kg: 10.0}
  coat: {length: wire, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Sealyham Terrier (about 10.5 in)", mass: "AKC breed standard: Sealyham Terrier (20-24 lb)", proportions: "estimate (short terrier group proportions)", form: "AKC breed standard: Sealyham Terrier", coat: "AKC breed standard: Sealyham Terrier"}
- id: airedale
  name: "Airedale"
  wordnet: "Airedale, Airedale terrier"
  synset: n02096051
  imagenet: [191]
  species: dog
  morphology: {shoulder_height_m: 0.58, body_length_m: 0.58, leg_fraction: 0.52, head_length_m: 0.244, muzzle_ratio: 1.0, skull_width: 0.4, ear_type: button, ear_size: 0.3, tail_length_m: 0.0696, tail_carriage: docked, build: medium, mass_kg: 23.0}
  coat: {length: wire, pattern: saddle, colours: [{name: tan, srgb: [0.72, 0.45, 0.22]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Airedale Terrier (about 23 in)", mass: "estimate", proportions: "estimate (terrier group proportions)", form: "AKC breed standard: Airedale Terrier", coat: "AKC breed standard: Airedale Terrier"}
- id: cairn
  name: "cairn"
  wordnet: "cairn, cairn terrier"
  synset: n02096177
  imagenet: [192]
  species: dog
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.3, leg_fraction: 0.38, head_length_m: 0.12, muzzle_ratio: 0.8, skull_width: 0.55, ear_type: erect, ear_size: 0.35, tail_length_m: 0.135, tail_carriage: straight, build: sturdy, mass_kg: 6.3}
  coat: {length: wire, pattern: solid, colours: [{name: wheaten, srgb: [0.86, 0.74, 0.52]}, {name: red, srgb: [0.70, 0.36, 0.15]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}]}
  source: {height: "AKC breed standard: Cairn Terrier (9.5-10 in)", mass: "AKC breed standard: Cairn Terrier (13-14 lb)", proportions: "estimate (short terrier group proportions)", form: "AKC breed standard: Cairn Terrier", coat: "AKC breed standard: Cairn Terrier"}
- id: australian_terrier
  name: "Australian terrier"
  wordnet: "Australian terrier"
  synset: n02096294
  imagenet: [193]
  species: dog
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.338, leg_fraction: 0.38, head_length_m: 0.12, muzzle_ratio: 0.8, skull_width: 0.55, ear_type: erect, ear_size: 0.35, tail_length_m: 0.0405, tail_carriage: docked, build: sturdy, mass_kg: 6.5}
  coat: {length: wire, pattern: tan_points, colours: [{name: blue, srgb: [0.44, 0.46, 0.49]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: red, srgb: [0.70, 0.36, 0.15]}, {name: sand, srgb: [0.90, 0.76, 0.56]}]}
  source: {height: "AKC breed standard: Australian Terrier (10-11 in)", mass: "estimate", proportions: "estimate (short terrier group proportions)", form: "AKC breed standard: Australian Terrier", coat: "AKC breed standard: Australian Terrier"}
- id: dandie_dinmont
  name: "Dandie Dinmont"
  wordnet: "Dandie Dinmont, Dandie Dinmont terrier"
  synset: n02096437
  imagenet: [194]
  species: dog
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.45, leg_fraction: 0.38, head_length_m: 0.12, muzzle_ratio: 0.8, skull_width: 0.62, ear_type: drop, ear_size: 0.5, tail_length_m: 0.248, tail_carriage: sickle, build: sturdy, mass_kg: 9.0}
  coat: {length: medium, pattern: solid, colours: [{name: pepper, srgb: [0.40, 0.40, 0.40]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}]}
  source: {height: "AKC breed standard: Dandie Dinmont Terrier (8-11 in)", mass: "AKC breed standard: Dandie Dinmont Terrier (18-24 lb)", proportions: "estimate (short terrier group proportions)", form: "AKC breed standard: Dandie Dinmont Terrier", coat: "AKC breed standard: Dandie Dinmont Terrier"}
- id: boston_bull
  name: "Boston bull"
  wordnet: "Boston bull, Boston terrier"
  synset: n02096585
  imagenet: [195]
  species: dog
  morphology: {shoulder_height_m: 0.41, body_length_m: 0.43, leg_fraction: 0.5, head_length_m: 0.156, muzzle_ratio: 0.3, skull_width: 0.88, ear_type: erect, ear_size: 0.45, tail_length_m: 0.108, tail_carriage: straight, build: sturdy, mass_kg: 9.0}
  coat: {length: smooth, pattern: tuxedo, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}]}
  source: {height: "estimate", mass: "AKC breed standard: Boston Terrier (not to exceed 25 lb)", proportions: "estimate (brachy group proportions)", form: "AKC breed standard: Boston Terrier", coat: "AKC breed standard: Boston Terrier"}
- id: miniature_schnauzer
  name: "miniature schnauzer"
  wordnet: "miniature schnauzer"
  synset: n02097047
  imagenet: [196]
  species: dog
  morphology: {shoulder_height_m: 0.33, body_length_m: 0.33, leg_fraction: 0.53, head_length_m: 0.139, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: button, ear_size: 0.35, tail_length_m: 0.0396, tail_carriage: docked, build: lean, mass_kg: 7.0}
  coat: {length: wire, pattern: grizzle, colours: [{name: pepper, srgb: [0.40, 0.40, 0.40]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: silver, srgb: [0.76, 0.76, 0.74]}]}
  source: {height: "AKC breed standard: Miniature Schnauzer (12-14 in)", mass: "estimate", proportions: "estimate (pinscher group proportions)", form: "AKC breed standard: Miniature Schnauzer", coat: "AKC breed standard: Miniature Schnauzer"}
- id: giant_schnauzer
  name: "giant schnauzer"
  wordnet: "giant schnauzer"
  synset: n02097130
  imagenet: [197]
  species: dog
  morphology: {shoulder_height_m: 0.65, body_length_m: 0.65, leg_fraction: 0.53, head_length_m: 0.273, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: button, ear_size: 0.35, tail_length_m: 0.078, tail_carriage: docked, build: sturdy, mass_kg: 38.0}
  coat: {length: wire, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: pepper, srgb: [0.40, 0.40, 0.40]}]}
  source: {height: "AKC breed standard: Giant Schnauzer (23.5-27.5 in)", mass: "estimate", proportions: "estimate (pinscher group proportions)", form: "AKC breed standard: Giant Schnauzer", coat: "AKC breed standard: Giant Schnauzer"}
- id: standard_schnauzer
  name: "standard schnauzer"
  wordnet: "standard schnauzer"
  synset: n02097209
  imagenet: [198]
  species: dog
  morphology: {shoulder_height_m: 0.47, body_length_m: 0.47, leg_fraction: 0.53, head_length_m: 0.197, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: button, ear_size: 0.35, tail_length_m: 0.0564, tail_carriage: docked, build: medium, mass_kg: 16.0}
  coat: {length: wire, pattern: grizzle, colours: [{name: pepper, srgb: [0.40, 0.40, 0.40]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Standard Schnauzer (17.5-19.5 in)", mass: "estimate", proportions: "estimate (pinscher group proportions)", form: "AKC breed standard: Standard Schnauzer", coat: "AKC breed standard: Standard Schnauzer"}
- id: scotch_terrier
  name: "Scotch terrier"
  wordnet: "Scotch terrier, Scottish terrier, Scottie"
  synset: n02097298
  imagenet: [199]
  species: dog
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.35, leg_fraction: 0.38, head_length_m: 0.12, muzzle_ratio: 1.0, skull_width: 0.42, ear_type: erect, ear_size: 0.35, tail_length_m: 0.158, tail_carriage: straight, build: sturdy, mass_kg: 9.5}
  coat: {length: wire, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: wheaten, srgb: [0.86, 0.74, 0.52]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}]}
  source: {height: "AKC breed standard: Scottish Terrier (about 10 in)", mass: "AKC breed standard: Scottish Terrier (18-22 lb)", proportions: "estimate (short terrier group proportions)", form: "AKC breed standard: Scottish Terrier", coat: "AKC breed standard: Scottish Terrier"}
- id: tibetan_terrier
  name: "Tibetan terrier"
  wordnet: "Tibetan terrier, chrysanthemum dog"
  synset: n02097474
  imagenet: [200]
  species: dog
  morphology: {shoulder_height_m: 0.39, body_length_m: 0.39, leg_fraction: 0.52, head_length_m: 0.164, muzzle_ratio: 0.8, skull_width: 0.55, ear_type: drop, ear_size: 0.45, tail_length_m: 0.234, tail_carriage: curled, build: lean, mass_kg: 10.0}
  coat: {length: long, pattern: piebald, colours: [{name: gold, srgb: [0.85, 0.64, 0.36]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "AKC breed standard: Tibetan Terrier (15-16 in)", mass: "AKC breed standard: Tibetan Terrier (18-30 lb)", proportions: "estimate (terrier group proportions)", form: "AKC breed standard: Tibetan Terrier", coat: "AKC breed standard: Tibetan Terrier"}
- id: silky_terrier
  name: "silky terrier"
  wordnet: "silky terrier, Sydney silky"
  synset: n02097658
  imagenet: [201]
  species: dog
  morphology: {shoulder_height_m: 0.24, body_length_m: 0.252, leg_fraction: 0.5, head_length_m: 0.115, muzzle_ratio: 0.6, skull_width: 0.68, ear_type: erect, ear_size: 0.45, tail_length_m: 0.0302, tail_carriage: docked, build: slender, mass_kg: 4.5}
  coat: {length: long, pattern: tan_points, colours: [{name: blue, srgb: [0.44, 0.46, 0.49]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "AKC breed standard: Silky Terrier (9-10 in)", mass: "estimate", proportions: "estimate (toy group proportions)", form: "AKC breed standard: Silky Terrier", coat: "AKC breed standard: Silky Terrier"}
- id: soft_coated_wheaten_terrier
  name: "soft-coated wheaten terrier"
  wordnet: "soft-coated wheaten terrier"
  synset: n02098105
  imagenet: [202]
  species: dog
  morphology: {shoulder_height_m: 0.46, body_length_m: 0.46, leg_fraction: 0.52, head_length_m: 0.193, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: button, ear_size: 0.3, tail_length_m: 0.0552, tail_carriage: docked, build: medium, mass_kg: 16.0}
  coat: {length: medium, pattern: solid, colours: [{name: wheaten, srgb: [0.86, 0.74, 0.52]}]}
  source: {height: "AKC breed standard: Soft Coated Wheaten Terrier (17-19 in)", mass: "AKC breed standard: Soft Coated Wheaten Terrier (30-40 lb)", proportions: "estimate (terrier group proportions)", form: "AKC breed standard: Soft Coated Wheaten Terrier", coat: "AKC breed standard: Soft Coated Wheaten Terrier"}
- id: west_highland_white_terrier
  name: "West Highland white terrier"
  wordnet: "West Highland white terrier"
  synset: n02098286
  imagenet: [203]
  species: dog
  morphology: {shoulder_height_m: 0.27, body_length_m: 0.324, leg_fraction: 0.38, head_length_m: 0.13, muzzle_ratio: 0.75, skull_width: 0.6, ear_type: erect, ear_size: 0.35, tail_length_m: 0.146, tail_carriage: straight, build: sturdy, mass_kg: 7.5}
  coat: {length: wire, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: West Highland White Terrier (10-11 in)", mass: "estimate", proportions: "estimate (short terrier group proportions)", form: "AKC breed standard: West Highland White Terrier", coat: "AKC breed standard: West Highland White Terrier"}
- id: lhasa
  name: "Lhasa"
  wordnet: "Lhasa, Lhasa apso"
  synset: n02098413
  imagenet: [204]
  species: dog
  morphology: {shoulder_height_m: 0.26, body_length_m: 0.325, leg_fraction: 0.42, head_length_m: 0.0936, muzzle_ratio: 0.5, skull_width: 0.7, ear_type: drop, ear_size: 0.35, tail_length_m: 0.146, tail_carriage: curled, build: sturdy, mass_kg: 6.5}
  coat: {length: long, pattern: solid, colours: [{name: gold, srgb: [0.85, 0.64, 0.36]}, {name: cream, srgb: [0.93, 0.87, 0.74]}, {name: grizzle, srgb: [0.50, 0.46, 0.42]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Lhasa Apso (10-11 in)", mass: "estimate", proportions: "estimate (toy brachy group proportions)", form: "AKC breed standard: Lhasa Apso", coat: "AKC breed standard: Lhasa Apso"}
- id: flat_coated_retriever
  name: "flat-coated retriever"
  wordnet: "flat-coated retriever"
  synset: n02099267
  imagenet: [205]
  species: dog
  morphology: {shoulder_height_m: 0.6, body_length_m: 0.66, leg_fraction: 0.5, head_length_m: 0.252, muzzle_ratio: 1.0, skull_width: 0.42, ear_type: drop, ear_size: 0.4, tail_length_m: 0.429, tail_carriage: straight, build: lean, mass_kg: 30.0}
  coat: {length: medium, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: liver, srgb: [0.40, 0.22, 0.14]}]}
  source: {height: "AKC breed standard: Flat-Coated Retriever (22-24.5 in)", mass: "estimate", proportions: "estimate (retriever group proportions)", form: "AKC breed standard: Flat-Coated Retriever", coat: "AKC breed standard: Flat-Coated Retriever"}
- id: curly_coated_retriever
  name: "curly-coated retriever"
  wordnet: "curly-coated retriever"
  synset: n02099429
  imagenet: [206]
  species: dog
  morphology: {shoulder_height_m: 0.65, body_length_m: 0.715, leg_fraction: 0.5, head_length_m: 0.273, muzzle_ratio: 1.0, skull_width: 0.52, ear_type: drop, ear_size: 0.4, tail_length_m: 0.465, tail_carriage: straight, build: lean, mass_kg: 34.0}
  coat: {length: curly, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: liver, srgb: [0.40, 0.22, 0.14]}]}
  source: {height: "AKC breed standard: Curly-Coated Retriever (23-27 in)", mass: "estimate", proportions: "estimate (retriever group proportions)", form: "AKC breed standard: Curly-Coated Retriever", coat: "AKC breed standard: Curly-Coated Retriever"}
- id: golden_retriever
  name: "golden retriever"
  wordnet: "golden retriever"
  synset: n02099601
  imagenet: [207]
  species: dog
  morphology: {shoulder_height_m: 0.58, body_length_m: 0.638, leg_fraction: 0.5, head_length_m: 0.244, muzzle_ratio: 1.0, skull_width: 0.52, ear_type: drop, ear_size: 0.4, tail_length_m: 0.415, tail_carriage: straight, build: medium, mass_kg: 31.0}
  coat: {length: medium, pattern: solid, colours: [{name: gold, srgb: [0.85, 0.64, 0.36]}, {name: cream, srgb: [0.93, 0.87, 0.74]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "FCI-Standard N° 111: Golden Retriever (51-61 cm)", mass: "AKC breed standard: Golden Retriever (55-75 lb)", proportions: "estimate (retriever group proportions)", form: "FCI-Standard N° 111: Golden Retriever", coat: "FCI-Standard N° 111: Golden Retriever"}
- id: labrador_retriever
  name: "Labrador retriever"
  wordnet: "Labrador retriever"
  synset: n02099712
  imagenet: [208]
  species: dog
  aliases: [labrador]
  morphology: {shoulder_height_m: 0.56, body_length_m: 0.616, leg_fraction: 0.5, head_length_m: 0.235, muzzle_ratio: 1.0, skull_width: 0.56, ear_type: drop, ear_size: 0.4, tail_length_m: 0.4, tail_carriage: straight, build: sturdy, mass_kg: 32.0}
  coat: {length: short, pattern: solid, colours: [{name: yellow, srgb: [0.86, 0.70, 0.45]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: chocolate, srgb: [0.30, 0.18, 0.11]}]}
  source: {height: "FCI-Standard N° 122: Labrador Retriever (54-57 cm)", mass: "AKC breed standard: Labrador Retriever (55-80 lb)", proportions: "estimate (retriever group proportions)", form: "FCI-Standard N° 122: Labrador Retriever", coat: "FCI-Standard N° 122: Labrador Retriever"}
- id: chesapeake_bay_retriever
  name: "Chesapeake Bay retriever"
  wordnet: "Chesapeake Bay retriever"
  synset: n02099849
  imagenet: [209]
  species: dog
  morphology: {shoulder_height_m: 0.6, body_length_m: 0.66, leg_fraction: 0.5, head_length_m: 0.252, muzzle_ratio: 1.0, skull_width: 0.52, ear_type: drop, ear_size: 0.4, tail_length_m: 0.429, tail_carriage: straight, build: medium, mass_kg: 32.0}
  coat: {length: short, pattern: solid, colours: [{name: brown, srgb: [0.36, 0.23, 0.13]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: wheaten, srgb: [0.86, 0.74, 0.52]}]}
  source: {height: "AKC breed standard: Chesapeake Bay Retriever (21-26 in)", mass: "AKC breed standard: Chesapeake Bay Retriever (55-80 lb)", proportions: "estimate (retriever group proportions)", form: "AKC breed standard: Chesapeake Bay Retriever", coat: "AKC breed standard: Chesapeake Bay Retriever"}
- id: german_short_haired_pointer
  name: "German short-haired pointer"
  wordnet: "German short-haired pointer"
  synset: n02100236
  imagenet: [210]
  species: dog
  morphology: {shoulder_height_m: 0.6, body_length_m: 0.63, leg_fraction: 0.54, head_length_m: 0.252, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: drop, ear_size: 0.45, tail_length_m: 0.189, tail_carriage: docked, build: lean, mass_kg: 29.0}
  coat: {length: smooth, pattern: ticked, colours: [{name: liver, srgb: [0.40, 0.22, 0.14]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: German Shorthaired Pointer (21-25 in)", mass: "AKC breed standard: German Shorthaired Pointer (45-70 lb)", proportions: "estimate (pointer group proportions)", form: "AKC breed standard: German Shorthaired Pointer", coat: "AKC breed standard: German Shorthaired Pointer"}
- id: vizsla
  name: "vizsla"
  wordnet: "vizsla, Hungarian pointer"
  synset: n02100583
  imagenet: [211]
  species: dog
  morphology: {shoulder_height_m: 0.58, body_length_m: 0.609, leg_fraction: 0.54, head_length_m: 0.244, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: drop, ear_size: 0.45, tail_length_m: 0.274, tail_carriage: docked, build: lean, mass_kg: 25.0}
  coat: {length: smooth, pattern: solid, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: gold, srgb: [0.85, 0.64, 0.36]}]}
  source: {height: "AKC breed standard: Vizsla (21-24 in)", mass: "estimate", proportions: "estimate (pointer group proportions)", form: "AKC breed standard: Vizsla", coat: "AKC breed standard: Vizsla"}
- id: english_setter
  name: "English setter"
  wordnet: "English setter"
  synset: n02100735
  imagenet: [212]
  species: dog
  morphology: {shoulder_height_m: 0.63, body_length_m: 0.662, leg_fraction: 0.53, head_length_m: 0.265, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: drop, ear_size: 0.5, tail_length_m: 0.43, tail_carriage: straight, build: lean, mass_kg: 29.0}
  coat: {length: long, pattern: ticked, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: orange, srgb: [0.86, 0.52, 0.22]}]}
  source: {height: "AKC breed standard: English Setter (about 24-25 in)", mass: "estimate", proportions: "estimate (setter group proportions)", form: "AKC breed standard: English Setter", coat: "AKC breed standard: English Setter"}
- id: irish_setter
  name: "Irish setter"
  wordnet: "Irish setter, red setter"
  synset: n02100877
  imagenet: [213]
  species: dog
  morphology: {shoulder_height_m: 0.66, body_length_m: 0.693, leg_fraction: 0.53, head_length_m: 0.277, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: drop, ear_size: 0.5, tail_length_m: 0.45, tail_carriage: straight, build: lean, mass_kg: 30.0}
  coat: {length: long, pattern: solid, colours: [{name: mahogany, srgb: [0.52, 0.22, 0.10]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "AKC breed standard: Irish Setter (25-27 in)", mass: "AKC breed standard: Irish Setter (60-70 lb)", proportions: "estimate (setter group proportions)", form: "AKC breed standard: Irish Setter", coat: "AKC breed standard: Irish Setter"}
- id: gordon_setter
  name: "Gordon setter"
  wordnet: "Gordon setter"
  synset: n02101006
  imagenet: [214]
  species: dog
  morphology: {shoulder_height_m: 0.63, body_length_m: 0.662, leg_fraction: 0.53, head_length_m: 0.265, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: drop, ear_size: 0.5, tail_length_m: 0.43, tail_carriage: straight, build: medium, mass_kg: 27.0}
  coat: {length: long, pattern: tan_points, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "AKC breed standard: Gordon Setter (23-27 in)", mass: "AKC breed standard: Gordon Setter (45-80 lb)", proportions: "estimate (setter group proportions)", form: "AKC breed standard: Gordon Setter", coat: "AKC breed standard: Gordon Setter"}
- id: brittany_spaniel
  name: "Brittany spaniel"
  wordnet: "Brittany spaniel"
  synset: n02101388
  imagenet: [215]
  species: dog
  morphology: {shoulder_height_m: 0.49, body_length_m: 0.49, leg_fraction: 0.53, head_length_m: 0.206, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: drop, ear_size: 0.4, tail_length_m: 0.049, tail_carriage: docked, build: lean, mass_kg: 16.0}
  coat: {length: medium, pattern: piebald, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: orange, srgb: [0.86, 0.52, 0.22]}, {name: liver, srgb: [0.40, 0.22, 0.14]}]}
  source: {height: "AKC breed standard: Brittany (17.5-20.5 in)", mass: "AKC breed standard: Brittany (30-40 lb)", proportions: "estimate (setter group proportions)", form: "AKC breed standard: Brittany", coat: "AKC breed standard: Brittany"}
- id: clumber
  name: "clumber"
  wordnet: "clumber, clumber spaniel"
  synset: n02101556
  imagenet: [216]
  species: dog
  morphology: {shoulder_height_m: 0.47, body_length_m: 0.634, leg_fraction: 0.4, head_length_m: 0.216, muzzle_ratio: 0.9, skull_width: 0.62, ear_type: drop, ear_size: 0.65, tail_length_m: 0.0761, tail_carriage: docked, build: stocky, mass_kg: 33.0}
  coat: {length: medium, pattern: piebald, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: lemon, srgb: [0.90, 0.78, 0.50]}, {name: orange, srgb: [0.86, 0.52, 0.22]}]}
  source: {height: "AKC breed standard: Clumber Spaniel (17-20 in)", mass: "AKC breed standard: Clumber Spaniel (55-85 lb)", proportions: "estimate (spaniel group proportions)", form: "AKC breed standard: Clumber Spaniel", coat: "AKC breed standard: Clumber Spaniel"}
- id: english_springer
  name: "English springer"
  wordnet: "English springer, English springer spaniel"
  synset: n02102040
  imagenet: [217]
  species: dog
  morphology: {shoulder_height_m: 0.5, body_length_m: 0.525, leg_fraction: 0.5, head_length_m: 0.23, muzzle_ratio: 0.9, skull_width: 0.55, ear_type: drop, ear_size: 0.65, tail_length_m: 0.063, tail_carriage: docked, build: medium, mass_kg: 21.0}
  coat: {length: medium, pattern: piebald, colours: [{name: liver, srgb: [0.40, 0.22, 0.14]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: English Springer Spaniel (19-20 in)", mass: "AKC breed standard: English Springer Spaniel (40-50 lb)", proportions: "estimate (spaniel group proportions)", form: "AKC breed standard: English Springer Spaniel", coat: "AKC breed standard: English Springer Spaniel"}
- id: welsh_springer_spaniel
  name: "Welsh springer spaniel"
  wordnet: "Welsh springer spaniel"
  synset: n02102177
  imagenet: [218]
  species: dog
  morphology: {shoulder_height_m: 0.47, body_length_m: 0.54, leg_fraction: 0.47, head_length_m: 0.216, muzzle_ratio: 0.9, skull_width: 0.55, ear_type: drop, ear_size: 0.65, tail_length_m: 0.0649, tail_carriage: docked, build: medium, mass_kg: 19.0}
  coat: {length: medium, pattern: piebald, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Welsh Springer Spaniel (17-19 in)", mass: "estimate", proportions: "estimate (spaniel group proportions)", form: "AKC breed standard: Welsh Springer Spaniel", coat: "AKC breed standard: Welsh Springer Spaniel"}
- id: cocker_spaniel
  name: "cocker spaniel"
  wordnet: "cocker spaniel, English cocker spaniel, cocker"
  synset: n02102318
  imagenet: [219]
  species: dog
  morphology: {shoulder_height_m: 0.4, body_length_m: 0.46, leg_fraction: 0.47, head_length_m: 0.184, muzzle_ratio: 0.9, skull_width: 0.55, ear_type: drop, ear_size: 0.65, tail_length_m: 0.0552, tail_carriage: docked, build: medium, mass_kg: 13.5}
  coat: {length: medium, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: gold, srgb: [0.85, 0.64, 0.36]}, {name: liver, srgb: [0.40, 0.22, 0.14]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: English Cocker Spaniel (15-17 in)", mass: "AKC breed standard: English Cocker Spaniel (26-34 lb)", proportions: "estimate (spaniel group proportions)", form: "AKC breed standard: English Cocker Spaniel", coat: "AKC breed standard: English Cocker Spaniel"}
- id: sussex_spaniel
  name: "Sussex spaniel"
  wordnet: "Sussex spaniel"
  synset: n02102480
  imagenet: [220]
  species: dog
  morphology: {shoulder_height_m: 0.38, body_length_m: 0.57, leg_fraction: 0.4, head_length_m: 0.175, muzzle_ratio: 0.9, skull_width: 0.55, ear_type: drop, ear_size: 0.65, tail_length_m: 0.0684, tail_carriage: docked, build: stocky, mass_kg: 20.0}
  coat: {length: medium, pattern: solid, colours: [{name: liver, srgb: [0.40, 0.22, 0.14]}, {name: gold, srgb: [0.85, 0.64, 0.36]}]}
  source: {height: "AKC breed standard: Sussex Spaniel (13-15 in)", mass: "AKC breed standard: Sussex Spaniel (35-45 lb)", proportions: "estimate (spaniel group proportions)", form: "AKC breed standard: Sussex Spaniel", coat: "AKC breed standard: Sussex Spaniel"}
- id: irish_water_spaniel
  name: "Irish water spaniel"
  wordnet: "Irish water spaniel"
  synset: n02102973
  imagenet: [221]
  species: dog
  morphology: {shoulder_height_m: 0.56, body_length_m: 0.616, leg_fraction: 0.5, head_length_m: 0.235, muzzle_ratio: 1.0, skull_width: 0.52, ear_type: drop, ear_size: 0.6, tail_length_m: 0.277, tail_carriage: straight, build: medium, mass_kg: 25.0}
  coat: {length: curly, pattern: solid, colours: [{name: liver, srgb: [0.40, 0.22, 0.14]}]}
  source: {height: "AKC breed standard: Irish Water Spaniel (21-24 in)", mass: "AKC breed standard: Irish Water Spaniel (45-68 lb)", proportions: "estimate (retriever group proportions)", form: "AKC breed standard: Irish Water Spaniel", coat: "AKC breed standard: Irish Water Spaniel"}
- id: kuvasz
  name: "kuvasz"
  wordnet: "kuvasz"
  synset: n02104029
  imagenet: [222]
  species: dog
  morphology: {shoulder_height_m: 0.72, body_length_m: 0.792, leg_fraction: 0.5, head_length_m: 0.302, muzzle_ratio: 0.9, skull_width: 0.56, ear_type: drop, ear_size: 0.35, tail_length_m: 0.515, tail_carriage: straight, build: sturdy, mass_kg: 45.0}
  coat: {length: medium, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Kuvasz (26-30 in)", mass: "AKC breed standard: Kuvasz (70-115 lb)", proportions: "estimate (mountain group proportions)", form: "AKC breed standard: Kuvasz", coat: "AKC breed standard: Kuvasz"}
- id: schipperke
  name: "schipperke"
  wordnet: "schipperke"
  synset: n02104365
  imagenet: [223]
  species: dog
  morphology: {shoulder_height_m: 0.31, body_length_m: 0.326, leg_fraction: 0.5, head_length_m: 0.124, muzzle_ratio: 0.8, skull_width: 0.58, ear_type: erect, ear_size: 0.35, tail_length_m: 0.0163, tail_carriage: docked, build: medium, mass_kg: 6.0}
  coat: {length: medium, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Schipperke (10-13 in)", mass: "AKC breed standard: Schipperke (10-16 lb)", proportions: "estimate (spitz group proportions)", form: "AKC breed standard: Schipperke", coat: "AKC breed standard: Schipperke"}
- id: groenendael
  name: "groenendael"
  wordnet: "groenendael"
  synset: n02105056
  imagenet: [224]
  species: dog
  morphology: {shoulder_height_m: 0.62, body_length_m: 0.682, leg_fraction: 0.5, head_length_m: 0.26, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: erect, ear_size: 0.45, tail_length_m: 0.443, tail_carriage: sickle, build: lean, mass_kg: 27.0}
  coat: {length: long, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Belgian Sheepdog (22-26 in)", mass: "estimate", proportions: "estimate (herding group proportions)", form: "AKC breed standard: Belgian Sheepdog", coat: "AKC breed standard: Belgian Sheepdog"}
- id: malinois
  name: "malinois"
  wordnet: "malinois"
  synset: n02105162
  imagenet: [225]
  species: dog
  morphology: {shoulder_height_m: 0.62, body_length_m: 0.682, leg_fraction: 0.5, head_length_m: 0.26, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: erect, ear_size: 0.45, tail_length_m: 0.443, tail_carriage: sickle, build: lean, mass_kg: 27.0}
  coat: {length: short, pattern: mask, colours: [{name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Belgian Malinois (22-26 in)", mass: "estimate", proportions: "estimate (herding group proportions)", form: "AKC breed standard: Belgian Malinois", coat: "AKC breed standard: Belgian Malinois"}
- id: briard
  name: "briard"
  wordnet: "briard"
  synset: n02105251
  imagenet: [226]
  species: dog
  morphology: {shoulder_height_m: 0.64, body_length_m: 0.704, leg_fraction: 0.5, head_length_m: 0.269, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.42, tail_length_m: 0.458, tail_carriage: straight, build: medium, mass_kg: 33.0}
  coat: {length: long, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: grey, srgb: [0.55, 0.55, 0.54]}]}
  source: {height: "AKC breed standard: Briard (22-27 in)", mass: "estimate", proportions: "estimate (herding group proportions)", form: "AKC breed standard: Briard", coat: "AKC breed standard: Briard"}
- id: kelpie
  name: "kelpie"
  wordnet: "kelpie"
  synset: n02105412
  imagenet: [227]
  species: dog
  morphology: {shoulder_height_m: 0.48, body_length_m: 0.528, leg_fraction: 0.5, head_length_m: 0.202, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: erect, ear_size: 0.45, tail_length_m: 0.343, tail_carriage: sickle, build: lean, mass_kg: 18.0}
  coat: {length: short, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: red, srgb: [0.70, 0.36, 0.15]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "ANKC breed standard: Australian Kelpie (43-51 cm)", mass: "estimate", proportions: "estimate (herding group proportions)", form: "ANKC breed standard: Australian Kelpie", coat: "ANKC breed standard: Australian Kelpie"}
- id: komondor
  name: "komondor"
  wordnet: "komondor"
  synset: n02105505
  imagenet: [228]
  species: dog
  morphology: {shoulder_height_m: 0.72, body_length_m: 0.792, leg_fraction: 0.5, head_length_m: 0.302, muzzle_ratio: 0.9, skull_width: 0.56, ear_type: drop, ear_size: 0.35, tail_length_m: 0.515, tail_carriage: straight, build: massive, mass_kg: 50.0}
  coat: {length: curly, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Komondor (at least 25.5-27.5 in; typical adult estimate)", mass: "AKC breed standard: Komondor (at least 80-100 lb; typical adult estimate)", proportions: "estimate (mountain group proportions)", form: "AKC breed standard: Komondor", coat: "AKC breed standard: Komondor"}
- id: old_english_sheepdog
  name: "Old English sheepdog"
  wordnet: "Old English sheepdog, bobtail"
  synset: n02105641
  imagenet: [229]
  species: dog
  morphology: {shoulder_height_m: 0.58, body_length_m: 0.58, leg_fraction: 0.5, head_length_m: 0.244, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: drop, ear_size: 0.42, tail_length_m: 0.029, tail_carriage: docked, build: sturdy, mass_kg: 32.0}
  coat: {length: long, pattern: bicolour, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: blue, srgb: [0.44, 0.46, 0.49]}]}
  source: {height: "AKC breed standard: Old English Sheepdog (21-22 in and upwards)", mass: "estimate", proportions: "estimate (herding group proportions)", form: "AKC breed standard: Old English Sheepdog", coat: "AKC breed standard: Old English Sheepdog"}
- id: shetland_sheepdog
  name: "Shetland sheepdog"
  wordnet: "Shetland sheepdog, Shetland sheep dog, Shetland"
  synset: n02105855
  imagenet: [230]
  species: dog
  morphology: {shoulder_height_m: 0.36, body_length_m: 0.396, leg_fraction: 0.5, head_length_m: 0.151, muzzle_ratio: 1.05, skull_width: 0.42, ear_type: semi-erect, ear_size: 0.42, tail_length_m: 0.257, tail_carriage: straight, build: lean, mass_kg: 8.0}
  coat: {length: long, pattern: sable, colours: [{name: sable, srgb: [0.58, 0.40, 0.22]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "AKC breed standard: Shetland Sheepdog (13-16 in)", mass: "estimate", proportions: "estimate (herding group proportions)", form: "AKC breed standard: Shetland Sheepdog", coat: "AKC breed standard: Shetland Sheepdog"}
- id: collie
  name: "collie"
  wordnet: "collie"
  synset: n02106030
  imagenet: [231]
  species: dog
  morphology: {shoulder_height_m: 0.6, body_length_m: 0.66, leg_fraction: 0.5, head_length_m: 0.252, muzzle_ratio: 1.1, skull_width: 0.38, ear_type: semi-erect, ear_size: 0.42, tail_length_m: 0.429, tail_carriage: straight, build: medium, mass_kg: 27.0}
  coat: {length: long, pattern: sable, colours: [{name: sable, srgb: [0.58, 0.40, 0.22]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "AKC breed standard: Collie (22-26 in)", mass: "AKC breed standard: Collie (50-75 lb)", proportions: "estimate (herding group proportions)", form: "AKC breed standard: Collie", coat: "AKC breed standard: Collie"}
- id: border_collie
  name: "Border collie"
  wordnet: "Border collie"
  synset: n02106166
  imagenet: [232]
  species: dog
  morphology: {shoulder_height_m: 0.52, body_length_m: 0.572, leg_fraction: 0.5, head_length_m: 0.218, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: semi-erect, ear_size: 0.42, tail_length_m: 0.372, tail_carriage: sickle, build: lean, mass_kg: 18.0}
  coat: {length: medium, pattern: bicolour, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Border Collie (18-22 in)", mass: "estimate", proportions: "estimate (herding group proportions)", form: "AKC breed standard: Border Collie", coat: "AKC breed standard: Border Collie"}
- id: bouvier_des_flandres
  name: "Bouvier des Flandres"
  wordnet: "Bouvier des Flandres, Bouviers des Flandres"
  synset: n02106382
  imagenet: [233]
  species: dog
  morphology: {shoulder_height_m: 0.64, body_length_m: 0.64, leg_fraction: 0.5, head_length_m: 0.269, muzzle_ratio: 0.7, skull_width: 0.48, ear_type: drop, ear_size: 0.42, tail_length_m: 0.0768, tail_carriage: docked, build: sturdy, mass_kg: 38.0}
  coat: {length: wire, pattern: solid, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}]}
  source: {height: "AKC breed standard: Bouvier des Flandres (23.5-27.5 in)", mass: "estimate", proportions: "estimate (herding group proportions)", form: "AKC breed standard: Bouvier des Flandres", coat: "AKC breed standard: Bouvier des Flandres"}
- id: rottweiler
  name: "Rottweiler"
  wordnet: "Rottweiler"
  synset: n02106550
  imagenet: [234]
  species: dog
  morphology: {shoulder_height_m: 0.64, body_length_m: 0.704, leg_fraction: 0.48, head_length_m: 0.269, muzzle_ratio: 0.7, skull_width: 0.66, ear_type: drop, ear_size: 0.3, tail_length_m: 0.0845, tail_carriage: docked, build: stocky, mass_kg: 50.0}
  coat: {length: short, pattern: tan_points, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: mahogany, srgb: [0.52, 0.22, 0.10]}]}
  source: {height: "AKC breed standard: Rottweiler (22-27 in)", mass: "estimate", proportions: "estimate (mastiff group proportions)", form: "AKC breed standard: Rottweiler", coat: "AKC breed standard: Rottweiler"}
- id: german_shepherd
  name: "German shepherd"
  wordnet: "German shepherd, German shepherd dog, German police dog, alsatian"
  synset: n02106662
  imagenet: [235]
  species: dog
  morphology: {shoulder_height_m: 0.62, body_length_m: 0.701, leg_fraction: 0.5, head_length_m: 0.248, muzzle_ratio: 1.0, skull_width: 0.48, ear_type: erect, ear_size: 0.45, tail_length_m: 0.42, tail_carriage: sickle, build: medium, mass_kg: 34.0}
  coat: {length: medium, pattern: saddle, colours: [{name: tan, srgb: [0.72, 0.45, 0.22]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "FCI-Standard N° 166: German Shepherd Dog (55-65 cm)", mass: "FCI-Standard N° 166: German Shepherd Dog (22-40 kg)", proportions: "FCI-Standard N° 166: German Shepherd Dog (body length 110-117 % of height, head 40 % of height); other ratios estimate", form: "FCI-Standard N° 166: German Shepherd Dog", coat: "FCI-Standard N° 166: German Shepherd Dog"}
- id: doberman
  name: "Doberman"
  wordnet: "Doberman, Doberman pinscher"
  synset: n02107142
  imagenet: [236]
  species: dog
  morphology: {shoulder_height_m: 0.68, body_length_m: 0.68, leg_fraction: 0.53, head_length_m: 0.286, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: erect, ear_size: 0.35, tail_length_m: 0.102, tail_carriage: docked, build: medium, mass_kg: 36.0}
  coat: {length: smooth, pattern: tan_points, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "AKC breed standard: Doberman Pinscher (24-28 in)", mass: "estimate", proportions: "estimate (pinscher group proportions)", form: "AKC breed standard: Doberman Pinscher", coat: "AKC breed standard: Doberman Pinscher"}
- id: miniature_pinscher
  name: "miniature pinscher"
  wordnet: "miniature pinscher"
  synset: n02107312
  imagenet: [237]
  species: dog
  morphology: {shoulder_height_m: 0.28, body_length_m: 0.28, leg_fraction: 0.53, head_length_m: 0.118, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: erect, ear_size: 0.5, tail_length_m: 0.042, tail_carriage: docked, build: lean, mass_kg: 4.5}
  coat: {length: smooth, pattern: tan_points, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "AKC breed standard: Miniature Pinscher (10-12.5 in)", mass: "estimate", proportions: "estimate (pinscher group proportions)", form: "AKC breed standard: Miniature Pinscher", coat: "AKC breed standard: Miniature Pinscher"}
- id: greater_swiss_mountain_dog
  name: "Greater Swiss Mountain dog"
  wordnet: "Greater Swiss Mountain dog"
  synset: n02107574
  imagenet: [238]
  species: dog
  morphology: {shoulder_height_m: 0.66, body_length_m: 0.726, leg_fraction: 0.5, head_length_m: 0.277, muzzle_ratio: 0.9, skull_width: 0.56, ear_type: drop, ear_size: 0.35, tail_length_m: 0.472, tail_carriage: straight, build: stocky, mass_kg: 55.0}
  coat: {length: short, pattern: tricolour, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "FCI-Standard N° 58: Great Swiss Mountain Dog (60-72 cm)", mass: "estimate", proportions: "estimate (mountain group proportions)", form: "FCI-Standard N° 58: Great Swiss Mountain Dog", coat: "FCI-Standard N° 58: Great Swiss Mountain Dog"}
- id: bernese_mountain_dog
  name: "Bernese mountain dog"
  wordnet: "Bernese mountain dog"
  synset: n02107683
  imagenet: [239]
  species: dog
  morphology: {shoulder_height_m: 0.65, body_length_m: 0.715, leg_fraction: 0.5, head_length_m: 0.273, muzzle_ratio: 0.9, skull_width: 0.56, ear_type: drop, ear_size: 0.35, tail_length_m: 0.465, tail_carriage: bushy, build: sturdy, mass_kg: 45.0}
  coat: {length: long, pattern: tricolour, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "FCI-Standard N° 45: Bernese Mountain Dog (58-70 cm)", mass: "estimate", proportions: "estimate (mountain group proportions)", form: "FCI-Standard N° 45: Bernese Mountain Dog", coat: "FCI-Standard N° 45: Bernese Mountain Dog"}
- id: appenzeller
  name: "Appenzeller"
  wordnet: "Appenzeller"
  synset: n02107908
  imagenet: [240]
  species: dog
  morphology: {shoulder_height_m: 0.53, body_length_m: 0.583, leg_fraction: 0.5, head_length_m: 0.223, muzzle_ratio: 0.9, skull_width: 0.56, ear_type: drop, ear_size: 0.35, tail_length_m: 0.379, tail_carriage: curled, build: medium, mass_kg: 25.0}
  coat: {length: short, pattern: tricolour, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "FCI-Standard N° 46: Appenzell Cattle Dog (50-56 cm)", mass: "estimate", proportions: "estimate (mountain group proportions)", form: "FCI-Standard N° 46: Appenzell Cattle Dog", coat: "FCI-Standard N° 46: Appenzell Cattle Dog"}
- id: entlebucher
  name: "EntleBucher"
  wordnet: "EntleBucher"
  synset: n02108000
  imagenet: [241]
  species: dog
  morphology: {shoulder_height_m: 0.48, body_length_m: 0.576, leg_fraction: 0.5, head_length_m: 0.202, muzzle_ratio: 0.9, skull_width: 0.56, ear_type: drop, ear_size: 0.35, tail_length_m: 0.374, tail_carriage: straight, build: sturdy, mass_kg: 25.0}
  coat: {length: short, pattern: tricolour, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "FCI-Standard N° 47: Entlebuch Cattle Dog (42-50 cm)", mass: "estimate", proportions: "estimate (mountain group proportions)", form: "FCI-Standard N° 47: Entlebuch Cattle Dog", coat: "FCI-Standard N° 47: Entlebuch Cattle Dog"}
- id: boxer
  name: "boxer"
  wordnet: "boxer"
  synset: n02108089
  imagenet: [242]
  species: dog
  morphology: {shoulder_height_m: 0.6, body_length_m: 0.6, leg_fraction: 0.52, head_length_m: 0.252, muzzle_ratio: 0.5, skull_width: 0.66, ear_type: drop, ear_size: 0.3, tail_length_m: 0.072, tail_carriage: docked, build: sturdy, mass_kg: 30.0}
  coat: {length: smooth, pattern: mask, colours: [{name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Boxer (21.5-25 in)", mass: "estimate", proportions: "AKC breed standard: Boxer (muzzle to skull 1:2); other ratios estimate", form: "AKC breed standard: Boxer (muzzle to skull 1:2)", coat: "AKC breed standard: Boxer (muzzle to skull 1:2)"}
- id: bull_mastiff
  name: "bull mastiff"
  wordnet: "bull mastiff"
  synset: n02108422
  imagenet: [243]
  species: dog
  morphology: {shoulder_height_m: 0.66, body_length_m: 0.726, leg_fraction: 0.48, head_length_m: 0.277, muzzle_ratio: 0.45, skull_width: 0.72, ear_type: drop, ear_size: 0.3, tail_length_m: 0.436, tail_carriage: straight, build: massive, mass_kg: 52.0}
  coat: {length: short, pattern: mask, colours: [{name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: red, srgb: [0.70, 0.36, 0.15]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}]}
  source: {height: "AKC breed standard: Bullmastiff (24-27 in)", mass: "AKC breed standard: Bullmastiff (100-130 lb)", proportions: "estimate (mastiff group proportions)", form: "AKC breed standard: Bullmastiff", coat: "AKC breed standard: Bullmastiff"}
- id: tibetan_mastiff
  name: "Tibetan mastiff"
  wordnet: "Tibetan mastiff"
  synset: n02108551
  imagenet: [244]
  species: dog
  morphology: {shoulder_height_m: 0.66, body_length_m: 0.726, leg_fraction: 0.48, head_length_m: 0.277, muzzle_ratio: 0.65, skull_width: 0.66, ear_type: drop, ear_size: 0.3, tail_length_m: 0.436, tail_carriage: curled, build: massive, mass_kg: 60.0}
  coat: {length: long, pattern: tan_points, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: gold, srgb: [0.85, 0.64, 0.36]}]}
  source: {height: "AKC breed standard: Tibetan Mastiff (at least 24-26 in; typical adult estimate)", mass: "estimate", proportions: "estimate (mastiff group proportions)", form: "AKC breed standard: Tibetan Mastiff", coat: "AKC breed standard: Tibetan Mastiff"}
- id: french_bulldog
  name: "French bulldog"
  wordnet: "French bulldog"
  synset: n02108915
  imagenet: [245]
  species: dog
  morphology: {shoulder_height_m: 0.3, body_length_m: 0.315, leg_fraction: 0.45, head_length_m: 0.114, muzzle_ratio: 0.15, skull_width: 0.88, ear_type: erect, ear_size: 0.55, tail_length_m: 0.0252, tail_carriage: straight, build: stocky, mass_kg: 11.0}
  coat: {length: smooth, pattern: brindle, colours: [{name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "estimate", mass: "AKC breed standard: French Bulldog (not to exceed 28 lb)", proportions: "estimate (brachy group proportions)", form: "AKC breed standard: French Bulldog", coat: "AKC breed standard: French Bulldog"}
- id: great_dane
  name: "Great Dane"
  wordnet: "Great Dane"
  synset: n02109047
  imagenet: [246]
  species: dog
  morphology: {shoulder_height_m: 0.8, body_length_m: 0.8, leg_fraction: 0.55, head_length_m: 0.336, muzzle_ratio: 0.9, skull_width: 0.45, ear_type: drop, ear_size: 0.3, tail_length_m: 0.48, tail_carriage: straight, build: medium, mass_kg: 62.0}
  coat: {length: smooth, pattern: solid, colours: [{name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: blue, srgb: [0.44, 0.46, 0.49]}]}
  source: {height: "AKC breed standard: Great Dane (at least 28-30 in; typical adult estimate)", mass: "estimate", proportions: "estimate (mastiff group proportions)", form: "AKC breed standard: Great Dane", coat: "AKC breed standard: Great Dane"}
- id: saint_bernard
  name: "Saint Bernard"
  wordnet: "Saint Bernard, St Bernard"
  synset: n02109525
  imagenet: [247]
  species: dog
  morphology: {shoulder_height_m: 0.75, body_length_m: 0.825, leg_fraction: 0.48, head_length_m: 0.315, muzzle_ratio: 0.5, skull_width: 0.72, ear_type: drop, ear_size: 0.3, tail_length_m: 0.495, tail_carriage: straight, build: massive, mass_kg: 75.0}
  coat: {length: medium, pattern: piebald, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Saint Bernard (at least 25.5-27.5 in; typical adult estimate)", mass: "estimate", proportions: "estimate (mastiff group proportions)", form: "AKC breed standard: Saint Bernard", coat: "AKC breed standard: Saint Bernard"}
- id: eskimo_dog
  name: "Eskimo dog"
  wordnet: "Eskimo dog, husky"
  synset: n02109961
  imagenet: [248]
  species: dog
  morphology: {shoulder_height_m: 0.6, body_length_m: 0.6, leg_fraction: 0.5, head_length_m: 0.24, muzzle_ratio: 0.8, skull_width: 0.58, ear_type: erect, ear_size: 0.35, tail_length_m: 0.33, tail_carriage: curled, build: sturdy, mass_kg: 35.0}
  coat: {length: medium, pattern: bicolour, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "estimate", mass: "estimate", proportions: "estimate (spitz group proportions)", form: "estimate (Arctic sled dog; cf. CKC breed standard: Canadian Eskimo Dog)", coat: "estimate (Arctic sled dog; cf. CKC breed standard: Canadian Eskimo Dog)"}
- id: malamute
  name: "malamute"
  wordnet: "malamute, malemute, Alaskan malamute"
  synset: n02110063
  imagenet: [249]
  species: dog
  morphology: {shoulder_height_m: 0.61, body_length_m: 0.61, leg_fraction: 0.5, head_length_m: 0.244, muzzle_ratio: 0.8, skull_width: 0.58, ear_type: erect, ear_size: 0.3, tail_length_m: 0.336, tail_carriage: curled, build: sturdy, mass_kg: 38.0}
  coat: {length: medium, pattern: bicolour, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Alaskan Malamute (23-25 in)", mass: "AKC breed standard: Alaskan Malamute (75-85 lb)", proportions: "estimate (spitz group proportions)", form: "AKC breed standard: Alaskan Malamute", coat: "AKC breed standard: Alaskan Malamute"}
- id: siberian_husky
  name: "Siberian husky"
  wordnet: "Siberian husky"
  synset: n02110185
  imagenet: [250]
  species: dog
  aliases: [husky]
  morphology: {shoulder_height_m: 0.56, body_length_m: 0.616, leg_fraction: 0.5, head_length_m: 0.224, muzzle_ratio: 0.95, skull_width: 0.5, ear_type: erect, ear_size: 0.38, tail_length_m: 0.37, tail_carriage: sickle, build: lean, mass_kg: 23.0}
  coat: {length: medium, pattern: bicolour, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "FCI-Standard N° 270: Siberian Husky (50.5-60 cm)", mass: "FCI-Standard N° 270: Siberian Husky (15.5-28 kg)", proportions: "estimate (spitz group proportions)", form: "FCI-Standard N° 270: Siberian Husky", coat: "FCI-Standard N° 270: Siberian Husky"}
- id: dalmatian
  name: "dalmatian"
  wordnet: "dalmatian, coach dog, carriage dog"
  synset: n02110341
  imagenet: [251]
  species: dog
  morphology: {shoulder_height_m: 0.58, body_length_m: 0.609, leg_fraction: 0.54, head_length_m: 0.244, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: drop, ear_size: 0.45, tail_length_m: 0.365, tail_carriage: sickle, build: medium, mass_kg: 27.0}
  coat: {length: smooth, pattern: spotted, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: liver, srgb: [0.40, 0.22, 0.14]}]}
  source: {height: "AKC breed standard: Dalmatian (19-24 in)", mass: "estimate", proportions: "estimate (pointer group proportions)", form: "AKC breed standard: Dalmatian", coat: "AKC breed standard: Dalmatian"}
- id: affenpinscher
  name: "affenpinscher"
  wordnet: "affenpinscher, monkey pinscher, monkey dog"
  synset: n02110627
  imagenet: [252]
  species: dog
  morphology: {shoulder_height_m: 0.26, body_length_m: 0.286, leg_fraction: 0.42, head_length_m: 0.0936, muzzle_ratio: 0.3, skull_width: 0.85, ear_type: erect, ear_size: 0.35, tail_length_m: 0.0343, tail_carriage: docked, build: sturdy, mass_kg: 4.0}
  coat: {length: wire, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "AKC breed standard: Affenpinscher (9-11.5 in)", mass: "estimate", proportions: "estimate (toy brachy group proportions)", form: "AKC breed standard: Affenpinscher", coat: "AKC breed standard: Affenpinscher"}
- id: basenji
  name: "basenji"
  wordnet: "basenji"
  synset: n02110806
  imagenet: [253]
  species: dog
  morphology: {shoulder_height_m: 0.42, body_length_m: 0.42, leg_fraction: 0.54, head_length_m: 0.168, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: erect, ear_size: 0.45, tail_length_m: 0.168, tail_carriage: curled, build: lean, mass_kg: 10.5}
  coat: {length: smooth, pattern: bicolour, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "AKC breed standard: Basenji (16-17 in)", mass: "AKC breed standard: Basenji (22-24 lb)", proportions: "estimate (primitive group proportions)", form: "AKC breed standard: Basenji", coat: "AKC breed standard: Basenji"}
- id: pug
  name: "pug"
  wordnet: "pug, pug-dog"
  synset: n02110958
  imagenet: [254]
  species: dog
  morphology: {shoulder_height_m: 0.29, body_length_m: 0.29, leg_fraction: 0.42, head_length_m: 0.104, muzzle_ratio: 0.12, skull_width: 0.9, ear_type: rose, ear_size: 0.35, tail_length_m: 0.087, tail_carriage: curled, build: sturdy, mass_kg: 7.5}
  coat: {length: smooth, pattern: mask, colours: [{name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "estimate", mass: "FCI-Standard N° 253: Pug (6.3-8.1 kg)", proportions: "estimate (toy brachy group proportions)", form: "FCI-Standard N° 253: Pug", coat: "FCI-Standard N° 253: Pug"}
- id: leonberg
  name: "Leonberg"
  wordnet: "Leonberg"
  synset: n02111129
  imagenet: [255]
  species: dog
  morphology: {shoulder_height_m: 0.75, body_length_m: 0.825, leg_fraction: 0.48, head_length_m: 0.315, muzzle_ratio: 0.9, skull_width: 0.52, ear_type: drop, ear_size: 0.3, tail_length_m: 0.495, tail_carriage: bushy, build: sturdy, mass_kg: 60.0}
  coat: {length: long, pattern: mask, colours: [{name: gold, srgb: [0.85, 0.64, 0.36]}, {name: red, srgb: [0.70, 0.36, 0.15]}, {name: sand, srgb: [0.90, 0.76, 0.56]}]}
  source: {height: "AKC breed standard: Leonberger (25.5-31.5 in)", mass: "estimate", proportions: "estimate (mastiff group proportions)", form: "AKC breed standard: Leonberger", coat: "AKC breed standard: Leonberger"}
- id: newfoundland
  name: "Newfoundland"
  wordnet: "Newfoundland, Newfoundland dog"
  synset: n02111277
  imagenet: [256]
  species: dog
  morphology: {shoulder_height_m: 0.7, body_length_m: 0.77, leg_fraction: 0.48, head_length_m: 0.294, muzzle_ratio: 0.6, skull_width: 0.66, ear_type: drop, ear_size: 0.3, tail_length_m: 0.462, tail_carriage: straight, build: massive, mass_kg: 60.0}
  coat: {length: medium, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: brown, srgb: [0.36, 0.23, 0.13]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Newfoundland (26-28 in)", mass: "AKC breed standard: Newfoundland (100-150 lb)", proportions: "estimate (mastiff group proportions)", form: "AKC breed standard: Newfoundland", coat: "AKC breed standard: Newfoundland"}
- id: great_pyrenees
  name: "Great Pyrenees"
  wordnet: "Great Pyrenees"
  synset: n02111500
  imagenet: [257]
  species: dog
  morphology: {shoulder_height_m: 0.74, body_length_m: 0.814, leg_fraction: 0.5, head_length_m: 0.311, muzzle_ratio: 0.9, skull_width: 0.56, ear_type: drop, ear_size: 0.35, tail_length_m: 0.529, tail_carriage: bushy, build: sturdy, mass_kg: 50.0}
  coat: {length: long, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Great Pyrenees (25-32 in)", mass: "AKC breed standard: Great Pyrenees (85 lb and up; typical adult estimate)", proportions: "estimate (mountain group proportions)", form: "AKC breed standard: Great Pyrenees", coat: "AKC breed standard: Great Pyrenees"}
- id: samoyed
  name: "Samoyed"
  wordnet: "Samoyed, Samoyede"
  synset: n02111889
  imagenet: [258]
  species: dog
  morphology: {shoulder_height_m: 0.55, body_length_m: 0.55, leg_fraction: 0.5, head_length_m: 0.22, muzzle_ratio: 0.8, skull_width: 0.58, ear_type: erect, ear_size: 0.35, tail_length_m: 0.303, tail_carriage: curled, build: medium, mass_kg: 25.0}
  coat: {length: long, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "AKC breed standard: Samoyed (19-23.5 in)", mass: "estimate", proportions: "estimate (spitz group proportions)", form: "AKC breed standard: Samoyed", coat: "AKC breed standard: Samoyed"}
- id: pomeranian
  name: "Pomeranian"
  wordnet: "Pomeranian"
  synset: n02112018
  imagenet: [259]
  species: dog
  morphology: {shoulder_height_m: 0.2, body_length_m: 0.2, leg_fraction: 0.5, head_length_m: 0.08, muzzle_ratio: 0.5, skull_width: 0.7, ear_type: erect, ear_size: 0.3, tail_length_m: 0.11, tail_carriage: curled, build: medium, mass_kg: 2.5}
  coat: {length: long, pattern: solid, colours: [{name: orange, srgb: [0.86, 0.52, 0.22]}, {name: cream, srgb: [0.93, 0.87, 0.74]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: sable, srgb: [0.58, 0.40, 0.22]}]}
  source: {height: "estimate", mass: "AKC breed standard: Pomeranian (3-7 lb)", proportions: "estimate (spitz group proportions)", form: "AKC breed standard: Pomeranian", coat: "AKC breed standard: Pomeranian"}
- id: chow
  name: "chow"
  wordnet: "chow, chow chow"
  synset: n02112137
  imagenet: [260]
  species: dog
  morphology: {shoulder_height_m: 0.48, body_length_m: 0.48, leg_fraction: 0.5, head_length_m: 0.192, muzzle_ratio: 0.55, skull_width: 0.72, ear_type: erect, ear_size: 0.25, tail_length_m: 0.264, tail_carriage: curled, build: stocky, mass_kg: 25.0}
  coat: {length: long, pattern: solid, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: blue, srgb: [0.44, 0.46, 0.49]}, {name: cream, srgb: [0.93, 0.87, 0.74]}, {name: cinnamon, srgb: [0.45, 0.27, 0.14]}]}
  source: {height: "AKC breed standard: Chow Chow (17-20 in)", mass: "estimate", proportions: "estimate (spitz group proportions)", form: "AKC breed standard: Chow Chow", coat: "AKC breed standard: Chow Chow"}
- id: keeshond
  name: "keeshond"
  wordnet: "keeshond"
  synset: n02112350
  imagenet: [261]
  species: dog
  morphology: {shoulder_height_m: 0.44, body_length_m: 0.44, leg_fraction: 0.5, head_length_m: 0.176, muzzle_ratio: 0.8, skull_width: 0.58, ear_type: erect, ear_size: 0.35, tail_length_m: 0.242, tail_carriage: curled, build: medium, mass_kg: 18.0}
  coat: {length: long, pattern: mask, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "AKC breed standard: Keeshond (17-18 in)", mass: "estimate", proportions: "estimate (spitz group proportions)", form: "AKC breed standard: Keeshond", coat: "AKC breed standard: Keeshond"}
- id: brabancon_griffon
  name: "Brabancon griffon"
  wordnet: "Brabancon griffon"
  synset: n02112706
  imagenet: [262]
  species: dog
  morphology: {shoulder_height_m: 0.23, body_length_m: 0.253, leg_fraction: 0.42, head_length_m: 0.0828, muzzle_ratio: 0.15, skull_width: 0.85, ear_type: semi-erect, ear_size: 0.35, tail_length_m: 0.0304, tail_carriage: docked, build: sturdy, mass_kg: 4.0}
  coat: {length: wire, pattern: solid, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "estimate", mass: "AKC breed standard: Brussels Griffon (8-10 lb)", proportions: "estimate (toy brachy group proportions)", form: "AKC breed standard: Brussels Griffon", coat: "AKC breed standard: Brussels Griffon"}
- id: pembroke
  name: "Pembroke"
  wordnet: "Pembroke, Pembroke Welsh corgi"
  synset: n02113023
  imagenet: [263]
  species: dog
  morphology: {shoulder_height_m: 0.27, body_length_m: 0.432, leg_fraction: 0.3, head_length_m: 0.149, muzzle_ratio: 0.75, skull_width: 0.58, ear_type: erect, ear_size: 0.45, tail_length_m: 0.0216, tail_carriage: docked, build: sturdy, mass_kg: 12.5}
  coat: {length: medium, pattern: bicolour, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: sable, srgb: [0.58, 0.40, 0.22]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Pembroke Welsh Corgi (10-12 in)", mass: "AKC breed standard: Pembroke Welsh Corgi (not exceeding 28-30 lb)", proportions: "estimate (corgi group proportions)", form: "AKC breed standard: Pembroke Welsh Corgi", coat: "AKC breed standard: Pembroke Welsh Corgi"}
- id: cardigan
  name: "Cardigan"
  wordnet: "Cardigan, Cardigan Welsh corgi"
  synset: n02113186
  imagenet: [264]
  species: dog
  morphology: {shoulder_height_m: 0.29, body_length_m: 0.464, leg_fraction: 0.3, head_length_m: 0.16, muzzle_ratio: 0.75, skull_width: 0.58, ear_type: erect, ear_size: 0.55, tail_length_m: 0.278, tail_carriage: bushy, build: sturdy, mass_kg: 15.0}
  coat: {length: medium, pattern: merle, colours: [{name: blue, srgb: [0.44, 0.46, 0.49]}, {name: red, srgb: [0.70, 0.36, 0.15]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "AKC breed standard: Cardigan Welsh Corgi (10.5-12.5 in)", mass: "AKC breed standard: Cardigan Welsh Corgi (25-38 lb)", proportions: "estimate (corgi group proportions)", form: "AKC breed standard: Cardigan Welsh Corgi", coat: "AKC breed standard: Cardigan Welsh Corgi"}
- id: toy_poodle
  name: "toy poodle"
  wordnet: "toy poodle"
  synset: n02113624
  imagenet: [265]
  species: dog
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.25, leg_fraction: 0.54, head_length_m: 0.1, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: drop, ear_size: 0.45, tail_length_m: 0.03, tail_carriage: docked, build: lean, mass_kg: 3.0}
  coat: {length: curly, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: apricot, srgb: [0.88, 0.66, 0.44]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: brown, srgb: [0.36, 0.23, 0.13]}]}
  source: {height: "AKC breed standard: Poodle (Toy variety: 10 in or under; typical adult estimate)", mass: "estimate", proportions: "estimate (poodle group proportions)", form: "AKC breed standard: Poodle", coat: "AKC breed standard: Poodle"}
- id: miniature_poodle
  name: "miniature poodle"
  wordnet: "miniature poodle"
  synset: n02113712
  imagenet: [266]
  species: dog
  morphology: {shoulder_height_m: 0.33, body_length_m: 0.33, leg_fraction: 0.54, head_length_m: 0.132, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: drop, ear_size: 0.45, tail_length_m: 0.0396, tail_carriage: docked, build: lean, mass_kg: 6.5}
  coat: {length: curly, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: apricot, srgb: [0.88, 0.66, 0.44]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: brown, srgb: [0.36, 0.23, 0.13]}]}
  source: {height: "AKC breed standard: Poodle (Miniature variety: over 10, up to 15 in)", mass: "estimate", proportions: "estimate (poodle group proportions)", form: "AKC breed standard: Poodle", coat: "AKC breed standard: Poodle"}
- id: standard_poodle
  name: "standard poodle"
  wordnet: "standard poodle"
  synset: n02113799
  imagenet: [267]
  species: dog
  morphology: {shoulder_height_m: 0.58, body_length_m: 0.58, leg_fraction: 0.54, head_length_m: 0.232, muzzle_ratio: 1.0, skull_width: 0.45, ear_type: drop, ear_size: 0.45, tail_length_m: 0.0696, tail_carriage: docked, build: lean, mass_kg: 24.0}
  coat: {length: curly, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: apricot, srgb: [0.88, 0.66, 0.44]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: brown, srgb: [0.36, 0.23, 0.13]}]}
  source: {height: "FCI-Standard N° 172: Poodle (Standard: 45-60 cm)", mass: "estimate", proportions: "estimate (poodle group proportions)", form: "FCI-Standard N° 172: Poodle", coat: "FCI-Standard N° 172: Poodle"}
- id: mexican_hairless
  name: "Mexican hairless"
  wordnet: "Mexican hairless"
  synset: n02113978
  imagenet: [268]
  species: dog
  morphology: {shoulder_height_m: 0.46, body_length_m: 0.46, leg_fraction: 0.54, head_length_m: 0.184, muzzle_ratio: 1.0, skull_width: 0.46, ear_type: erect, ear_size: 0.6, tail_length_m: 0.368, tail_carriage: straight, build: lean, mass_kg: 12.0}
  coat: {length: hairless, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: slate, srgb: [0.30, 0.30, 0.32]}, {name: bronze, srgb: [0.50, 0.34, 0.20]}]}
  source: {height: "AKC breed standard: Xoloitzcuintli (Standard variety: 18-23 in)", mass: "estimate", proportions: "estimate (primitive group proportions)", form: "AKC breed standard: Xoloitzcuintli", coat: "AKC breed standard: Xoloitzcuintli"}
- id: dachshund
  name: "dachshund"
  wordnet: null
  synset: null
  imagenet: null
  species: dog
  morphology: {shoulder_height_m: 0.22, body_length_m: 0.462, leg_fraction: 0.3, head_length_m: 0.121, muzzle_ratio: 1.0, skull_width: 0.5, ear_type: drop, ear_size: 0.55, tail_length_m: 0.231, tail_carriage: straight, build: sturdy, mass_kg: 11.0}
  coat: {length: smooth, pattern: solid, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: tan, srgb: [0.72, 0.45, 0.22]}]}
  source: {height: "estimate", mass: "AKC breed standard: Dachshund (standard: 16-32 lb)", proportions: "estimate (short hound group proportions)", form: "AKC breed standard: Dachshund", coat: "AKC breed standard: Dachshund"}
- id: bulldog
  name: "bulldog"
  wordnet: null
  synset: null
  imagenet: null
  species: dog
  morphology: {shoulder_height_m: 0.36, body_length_m: 0.396, leg_fraction: 0.42, head_length_m: 0.137, muzzle_ratio: 0.12, skull_width: 0.95, ear_type: rose, ear_size: 0.4, tail_length_m: 0.0594, tail_carriage: straight, build: stocky, mass_kg: 23.0}
  coat: {length: smooth, pattern: piebald, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: red, srgb: [0.70, 0.36, 0.15]}]}
  source: {height: "estimate", mass: "AKC breed standard: Bulldog (40-50 lb)", proportions: "estimate (brachy group proportions)", form: "AKC breed standard: Bulldog", coat: "AKC breed standard: Bulldog"}
- id: greyhound
  name: "greyhound"
  wordnet: null
  synset: null
  imagenet: null
  species: dog
  morphology: {shoulder_height_m: 0.72, body_length_m: 0.72, leg_fraction: 0.58, head_length_m: 0.288, muzzle_ratio: 1.2, skull_width: 0.42, ear_type: rose, ear_size: 0.3, tail_length_m: 0.648, tail_carriage: sickle, build: slender, mass_kg: 30.0}
  coat: {length: smooth, pattern: solid, colours: [{name: fawn, srgb: [0.80, 0.62, 0.42]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: brindle, srgb: [0.42, 0.28, 0.16]}, {name: blue, srgb: [0.44, 0.46, 0.49]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "estimate (FCI-Standard: Greyhound, 68-76 cm)", mass: "AKC breed standard: Greyhound (60-70 lb)", proportions: "estimate (sighthound group proportions)", form: "AKC breed standard: Greyhound", coat: "AKC breed standard: Greyhound"}
- id: tabby
  name: "tabby"
  wordnet: "tabby, tabby cat"
  synset: n02123045
  imagenet: [281]
  species: cat
  aliases: [domestic_shorthair]
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.362, leg_fraction: 0.5, head_length_m: 0.095, muzzle_ratio: 0.32, skull_width: 0.88, ear_type: erect, ear_size: 0.48, tail_length_m: 0.29, tail_carriage: straight, build: lean, mass_kg: 4.5}
  coat: {length: short, pattern: tabby, colours: [{name: brown_tabby, srgb: [0.60, 0.48, 0.33]}, {name: silver, srgb: [0.76, 0.76, 0.74]}, {name: ginger, srgb: [0.86, 0.52, 0.22]}]}
  source: {height: "estimate (adult domestic shorthair cat)", mass: "estimate", proportions: "estimate", form: "estimate (domestic cat)", coat: "estimate (domestic cat)"}
- id: tiger_cat
  name: "tiger cat"
  wordnet: "tiger cat"
  synset: n02123159
  imagenet: [282]
  species: cat
  morphology: {shoulder_height_m: 0.25, body_length_m: 0.362, leg_fraction: 0.5, head_length_m: 0.095, muzzle_ratio: 0.32, skull_width: 0.88, ear_type: erect, ear_size: 0.48, tail_length_m: 0.29, tail_carriage: straight, build: lean, mass_kg: 4.5}
  coat: {length: short, pattern: tabby, colours: [{name: brown_tabby, srgb: [0.60, 0.48, 0.33]}, {name: grey, srgb: [0.55, 0.55, 0.54]}]}
  source: {height: "estimate (adult domestic shorthair cat)", mass: "estimate", proportions: "estimate", form: "estimate (domestic cat, mackerel tabby)", coat: "estimate (domestic cat, mackerel tabby)"}
- id: persian_cat
  name: "Persian cat"
  wordnet: "Persian cat"
  synset: n02123394
  imagenet: [283]
  species: cat
  aliases: [persian]
  morphology: {shoulder_height_m: 0.26, body_length_m: 0.364, leg_fraction: 0.45, head_length_m: 0.0988, muzzle_ratio: 0.12, skull_width: 1.0, ear_type: round, ear_size: 0.3, tail_length_m: 0.2, tail_carriage: bushy, build: stocky, mass_kg: 4.8}
  coat: {length: long, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: cream, srgb: [0.93, 0.87, 0.74]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "estimate (CFA breed standard: Persian gives no size)", mass: "estimate", proportions: "estimate", form: "CFA breed standard: Persian", coat: "CFA breed standard: Persian"}
- id: siamese_cat
  name: "Siamese cat"
  wordnet: "Siamese cat, Siamese"
  synset: n02123597
  imagenet: [284]
  species: cat
  aliases: [siamese]
  morphology: {shoulder_height_m: 0.26, body_length_m: 0.39, leg_fraction: 0.6, head_length_m: 0.104, muzzle_ratio: 0.55, skull_width: 0.68, ear_type: erect, ear_size: 0.58, tail_length_m: 0.37, tail_carriage: straight, build: slender, mass_kg: 4.0}
  coat: {length: short, pattern: points, colours: [{name: cream, srgb: [0.93, 0.87, 0.74]}, {name: seal, srgb: [0.22, 0.15, 0.11]}]}
  source: {height: "estimate (CFA breed standard: Siamese gives no size)", mass: "estimate", proportions: "estimate", form: "CFA breed standard: Siamese", coat: "CFA breed standard: Siamese"}
- id: egyptian_cat
  name: "Egyptian cat"
  wordnet: "Egyptian cat"
  synset: n02124075
  imagenet: [285]
  species: cat
  morphology: {shoulder_height_m: 0.27, body_length_m: 0.392, leg_fraction: 0.58, head_length_m: 0.103, muzzle_ratio: 0.38, skull_width: 0.82, ear_type: erect, ear_size: 0.52, tail_length_m: 0.333, tail_carriage: straight, build: lean, mass_kg: 4.0}
  coat: {length: short, pattern: spotted, colours: [{name: silver, srgb: [0.76, 0.76, 0.74]}, {name: bronze, srgb: [0.50, 0.34, 0.20]}, {name: brown_tabby, srgb: [0.60, 0.48, 0.33]}]}
  source: {height: "estimate (CFA breed standard: Egyptian Mau gives no size)", mass: "estimate", proportions: "estimate", form: "CFA breed standard: Egyptian Mau", coat: "CFA breed standard: Egyptian Mau"}
- id: maine_coon
  name: "maine coon"
  wordnet: null
  synset: null
  imagenet: null
  species: cat
  morphology: {shoulder_height_m: 0.3, body_length_m: 0.465, leg_fraction: 0.55, head_length_m: 0.114, muzzle_ratio: 0.4, skull_width: 0.8, ear_type: erect, ear_size: 0.5, tail_length_m: 0.395, tail_carriage: bushy, build: sturdy, mass_kg: 7.0}
  coat: {length: long, pattern: tabby, colours: [{name: brown_tabby, srgb: [0.60, 0.48, 0.33]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: ginger, srgb: [0.86, 0.52, 0.22]}]}
  source: {height: "estimate", mass: "estimate", proportions: "estimate", form: "CFA breed standard: Maine Coon Cat", coat: "CFA breed standard: Maine Coon Cat"}
- id: british_shorthair
  name: "british shorthair"
  wordnet: null
  synset: null
  imagenet: null
  species: cat
  morphology: {shoulder_height_m: 0.28, body_length_m: 0.392, leg_fraction: 0.5, head_length_m: 0.106, muzzle_ratio: 0.28, skull_width: 0.98, ear_type: erect, ear_size: 0.38, tail_length_m: 0.274, tail_carriage: straight, build: stocky, mass_kg: 5.5}
  coat: {length: short, pattern: solid, colours: [{name: blue, srgb: [0.44, 0.46, 0.49]}, {name: cream, srgb: [0.93, 0.87, 0.74]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "estimate", mass: "estimate", proportions: "estimate", form: "estimate (GCCF breed standard: British Shorthair)", coat: "estimate (GCCF breed standard: British Shorthair)"}
- id: timber_wolf
  name: "timber wolf"
  wordnet: "timber wolf, grey wolf, gray wolf, Canis lupus"
  synset: n02114367
  imagenet: [269]
  species: wolf
  aliases: [grey_wolf]
  morphology: {shoulder_height_m: 0.8, body_length_m: 1.04, leg_fraction: 0.56, head_length_m: 0.264, muzzle_ratio: 1.1, skull_width: 0.5, ear_type: erect, ear_size: 0.35, tail_length_m: 0.468, tail_carriage: bushy, build: lean, mass_kg: 40.0}
  coat: {length: medium, pattern: agouti, colours: [{name: agouti_grey, srgb: [0.58, 0.54, 0.48]}, {name: black, srgb: [0.06, 0.05, 0.05]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "Mammalian Species No. 37: Canis lupus (Mech, 1974); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", mass: "Mammalian Species No. 37: Canis lupus (Mech, 1974); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: white_wolf
  name: "white wolf"
  wordnet: "white wolf, Arctic wolf, Canis lupus tundrarum"
  synset: n02114548
  imagenet: [270]
  species: wolf
  aliases: [arctic_wolf]
  morphology: {shoulder_height_m: 0.78, body_length_m: 0.998, leg_fraction: 0.54, head_length_m: 0.25, muzzle_ratio: 0.98, skull_width: 0.54, ear_type: erect, ear_size: 0.3, tail_length_m: 0.449, tail_carriage: bushy, build: medium, mass_kg: 45.0}
  coat: {length: medium, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "estimate (Canis lupus arctos; Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009))", mass: "estimate", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: red_wolf
  name: "red wolf"
  wordnet: "red wolf, maned wolf, Canis rufus, Canis niger"
  synset: n02114712
  imagenet: [271]
  species: wolf
  morphology: {shoulder_height_m: 0.68, body_length_m: 0.884, leg_fraction: 0.57, head_length_m: 0.224, muzzle_ratio: 1.1, skull_width: 0.46, ear_type: erect, ear_size: 0.42, tail_length_m: 0.398, tail_carriage: bushy, build: slender, mass_kg: 25.0}
  coat: {length: short, pattern: agouti, colours: [{name: red, srgb: [0.70, 0.36, 0.15]}, {name: agouti_grey, srgb: [0.58, 0.54, 0.48]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "Mammalian Species No. 22: Canis rufus (Paradiso & Nowak, 1972); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", mass: "Mammalian Species No. 22: Canis rufus (Paradiso & Nowak, 1972); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: coyote
  name: "coyote"
  wordnet: "coyote, prairie wolf, brush wolf, Canis latrans"
  synset: n02114855
  imagenet: [272]
  species: wolf
  morphology: {shoulder_height_m: 0.6, body_length_m: 0.78, leg_fraction: 0.56, head_length_m: 0.198, muzzle_ratio: 1.15, skull_width: 0.44, ear_type: erect, ear_size: 0.48, tail_length_m: 0.39, tail_carriage: bushy, build: slender, mass_kg: 13.0}
  coat: {length: medium, pattern: agouti, colours: [{name: agouti_grey, srgb: [0.58, 0.54, 0.48]}, {name: tan, srgb: [0.72, 0.45, 0.22]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "Mammalian Species No. 79: Canis latrans (Bekoff, 1977); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", mass: "Mammalian Species No. 79: Canis latrans (Bekoff, 1977); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: red_fox
  name: "red fox"
  wordnet: "red fox, Vulpes vulpes"
  synset: n02119022
  imagenet: [277]
  species: fox
  morphology: {shoulder_height_m: 0.38, body_length_m: 0.475, leg_fraction: 0.5, head_length_m: 0.152, muzzle_ratio: 1.15, skull_width: 0.44, ear_type: erect, ear_size: 0.58, tail_length_m: 0.38, tail_carriage: bushy, build: slender, mass_kg: 6.0}
  coat: {length: medium, pattern: mask, colours: [{name: rufous, srgb: [0.80, 0.40, 0.13]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "Mammalian Species No. 537: Vulpes vulpes (Larivière & Pasitschniak-Arts, 1996); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", mass: "Mammalian Species No. 537: Vulpes vulpes (Larivière & Pasitschniak-Arts, 1996); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: kit_fox
  name: "kit fox"
  wordnet: "kit fox, Vulpes macrotis"
  synset: n02119789
  imagenet: [278]
  species: fox
  morphology: {shoulder_height_m: 0.3, body_length_m: 0.375, leg_fraction: 0.52, head_length_m: 0.12, muzzle_ratio: 1.05, skull_width: 0.48, ear_type: erect, ear_size: 0.8, tail_length_m: 0.281, tail_carriage: bushy, build: slender, mass_kg: 2.2}
  coat: {length: medium, pattern: agouti, colours: [{name: sand, srgb: [0.90, 0.76, 0.56]}, {name: grey, srgb: [0.55, 0.55, 0.54]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "Mammalian Species No. 123: Vulpes macrotis (McGrew, 1979); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", mass: "Mammalian Species No. 123: Vulpes macrotis (McGrew, 1979); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: arctic_fox
  name: "Arctic fox"
  wordnet: "Arctic fox, white fox, Alopex lagopus"
  synset: n02120079
  imagenet: [279]
  species: fox
  morphology: {shoulder_height_m: 0.28, body_length_m: 0.364, leg_fraction: 0.44, head_length_m: 0.112, muzzle_ratio: 0.85, skull_width: 0.55, ear_type: erect, ear_size: 0.36, tail_length_m: 0.237, tail_carriage: bushy, build: medium, mass_kg: 3.5}
  coat: {length: long, pattern: solid, colours: [{name: white, srgb: [0.94, 0.93, 0.90]}, {name: blue, srgb: [0.44, 0.46, 0.49]}]}
  source: {height: "estimate (Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009): Vulpes lagopus)", mass: "estimate", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: grey_fox
  name: "grey fox"
  wordnet: "grey fox, gray fox, Urocyon cinereoargenteus"
  synset: n02120505
  imagenet: [280]
  species: fox
  morphology: {shoulder_height_m: 0.36, body_length_m: 0.45, leg_fraction: 0.5, head_length_m: 0.144, muzzle_ratio: 1.05, skull_width: 0.46, ear_type: erect, ear_size: 0.55, tail_length_m: 0.36, tail_carriage: bushy, build: slender, mass_kg: 4.5}
  coat: {length: medium, pattern: agouti, colours: [{name: grey, srgb: [0.55, 0.55, 0.54]}, {name: rufous, srgb: [0.80, 0.40, 0.13]}, {name: white, srgb: [0.94, 0.93, 0.90]}, {name: black, srgb: [0.06, 0.05, 0.05]}]}
  source: {height: "Mammalian Species No. 189: Urocyon cinereoargenteus (Fritzell & Haroldson, 1982); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", mass: "Mammalian Species No. 189: Urocyon cinereoargenteus (Fritzell & Haroldson, 1982); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: fennec_fox
  name: "fennec fox"
  wordnet: null
  synset: null
  imagenet: null
  species: fox
  morphology: {shoulder_height_m: 0.2, body_length_m: 0.25, leg_fraction: 0.52, head_length_m: 0.084, muzzle_ratio: 0.95, skull_width: 0.5, ear_type: erect, ear_size: 1.05, tail_length_m: 0.188, tail_carriage: bushy, build: slender, mass_kg: 1.2}
  coat: {length: medium, pattern: solid, colours: [{name: sand, srgb: [0.90, 0.76, 0.56]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "estimate (Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009): Vulpes zerda)", mass: "estimate", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: lion
  name: "lion"
  wordnet: "lion, king of beasts, Panthera leo"
  synset: n02129165
  imagenet: [291]
  species: lion
  aliases: [lion_male]
  morphology: {shoulder_height_m: 1.2, body_length_m: 1.5, leg_fraction: 0.52, head_length_m: 0.396, muzzle_ratio: 0.6, skull_width: 0.74, ear_type: round, ear_size: 0.22, tail_length_m: 0.9, tail_carriage: straight, build: massive, mass_kg: 190.0}
  coat: {length: short, pattern: solid, colours: [{name: tawny, srgb: [0.80, 0.62, 0.38]}, {name: gold, srgb: [0.85, 0.64, 0.36]}, {name: dark_brown, srgb: [0.26, 0.17, 0.10]}]}
  source: {height: "Mammalian Species No. 762: Panthera leo (Haas, Hayssen & Krausman, 2005); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", mass: "Mammalian Species No. 762: Panthera leo (Haas, Hayssen & Krausman, 2005); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: lioness
  name: "lioness"
  wordnet: null
  synset: null
  imagenet: null
  species: lion
  morphology: {shoulder_height_m: 1.0, body_length_m: 1.25, leg_fraction: 0.53, head_length_m: 0.31, muzzle_ratio: 0.6, skull_width: 0.7, ear_type: round, ear_size: 0.24, tail_length_m: 0.775, tail_carriage: straight, build: sturdy, mass_kg: 126.0}
  coat: {length: short, pattern: solid, colours: [{name: tawny, srgb: [0.80, 0.62, 0.38]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "Mammalian Species No. 762: Panthera leo (Haas, Hayssen & Krausman, 2005)", mass: "Mammalian Species No. 762: Panthera leo (Haas, Hayssen & Krausman, 2005)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: asiatic_lion
  name: "asiatic lion"
  wordnet: null
  synset: null
  imagenet: null
  species: lion
  morphology: {shoulder_height_m: 1.05, body_length_m: 1.31, leg_fraction: 0.52, head_length_m: 0.336, muzzle_ratio: 0.6, skull_width: 0.72, ear_type: round, ear_size: 0.23, tail_length_m: 0.814, tail_carriage: straight, build: sturdy, mass_kg: 160.0}
  coat: {length: short, pattern: solid, colours: [{name: tawny, srgb: [0.80, 0.62, 0.38]}, {name: gold, srgb: [0.85, 0.64, 0.36]}]}
  source: {height: "estimate (Panthera leo persica; Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009))", mass: "estimate", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: white_lion
  name: "white lion"
  wordnet: null
  synset: null
  imagenet: null
  species: lion
  morphology: {shoulder_height_m: 1.2, body_length_m: 1.5, leg_fraction: 0.52, head_length_m: 0.396, muzzle_ratio: 0.6, skull_width: 0.74, ear_type: round, ear_size: 0.22, tail_length_m: 0.9, tail_carriage: straight, build: massive, mass_kg: 190.0}
  coat: {length: short, pattern: solid, colours: [{name: cream, srgb: [0.93, 0.87, 0.74]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "estimate (as lion; leucistic colour morph)", mass: "estimate", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: brown_bear
  name: "brown bear"
  wordnet: "brown bear, bruin, Ursus arctos"
  synset: n02132136
  imagenet: [294]
  species: bear
  morphology: {shoulder_height_m: 1.1, body_length_m: 1.43, leg_fraction: 0.45, head_length_m: 0.396, muzzle_ratio: 0.95, skull_width: 0.6, ear_type: round, ear_size: 0.17, tail_length_m: 0.1, tail_carriage: short, build: massive, mass_kg: 300.0}
  coat: {length: long, pattern: solid, colours: [{name: brown, srgb: [0.36, 0.23, 0.13]}, {name: dark_brown, srgb: [0.26, 0.17, 0.10]}, {name: cinnamon, srgb: [0.45, 0.27, 0.14]}]}
  source: {height: "estimate (Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009): Ursus arctos)", mass: "estimate", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: american_black_bear
  name: "American black bear"
  wordnet: "American black bear, black bear, Ursus americanus, Euarctos americanus"
  synset: n02133161
  imagenet: [295]
  species: bear
  aliases: [black_bear]
  morphology: {shoulder_height_m: 0.85, body_length_m: 1.19, leg_fraction: 0.46, head_length_m: 0.306, muzzle_ratio: 1.0, skull_width: 0.56, ear_type: round, ear_size: 0.24, tail_length_m: 0.0952, tail_carriage: short, build: stocky, mass_kg: 120.0}
  coat: {length: medium, pattern: solid, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: cinnamon, srgb: [0.45, 0.27, 0.14]}, {name: brown, srgb: [0.36, 0.23, 0.13]}]}
  source: {height: "Mammalian Species No. 647: Ursus americanus (Larivière, 2001); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", mass: "Mammalian Species No. 647: Ursus americanus (Larivière, 2001); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: ice_bear
  name: "ice bear"
  wordnet: "ice bear, polar bear, Ursus Maritimus, Thalarctos maritimus"
  synset: n02134084
  imagenet: [296]
  species: bear
  aliases: [polar_bear]
  morphology: {shoulder_height_m: 1.25, body_length_m: 1.69, leg_fraction: 0.45, head_length_m: 0.4, muzzle_ratio: 1.05, skull_width: 0.52, ear_type: round, ear_size: 0.13, tail_length_m: 0.101, tail_carriage: short, build: massive, mass_kg: 420.0}
  coat: {length: long, pattern: solid, colours: [{name: cream, srgb: [0.93, 0.87, 0.74]}, {name: white, srgb: [0.94, 0.93, 0.90]}]}
  source: {height: "Mammalian Species No. 145: Ursus maritimus (DeMaster & Stirling, 1981); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", mass: "Mammalian Species No. 145: Ursus maritimus (DeMaster & Stirling, 1981); Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: sloth_bear
  name: "sloth bear"
  wordnet: "sloth bear, Melursus ursinus, Ursus ursinus"
  synset: n02134418
  imagenet: [297]
  species: bear
  morphology: {shoulder_height_m: 0.8, body_length_m: 1.12, leg_fraction: 0.46, head_length_m: 0.296, muzzle_ratio: 1.1, skull_width: 0.54, ear_type: round, ear_size: 0.25, tail_length_m: 0.0896, tail_carriage: short, build: stocky, mass_kg: 110.0}
  coat: {length: long, pattern: bicolour, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "estimate (Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009): Melursus ursinus)", mass: "estimate", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: grizzly_bear
  name: "grizzly bear"
  wordnet: null
  synset: null
  imagenet: null
  species: bear
  morphology: {shoulder_height_m: 1.1, body_length_m: 1.43, leg_fraction: 0.45, head_length_m: 0.396, muzzle_ratio: 0.95, skull_width: 0.62, ear_type: round, ear_size: 0.17, tail_length_m: 0.1, tail_carriage: short, build: massive, mass_kg: 320.0}
  coat: {length: long, pattern: solid, colours: [{name: brown, srgb: [0.36, 0.23, 0.13]}, {name: grizzle, srgb: [0.50, 0.46, 0.42]}, {name: cinnamon, srgb: [0.45, 0.27, 0.14]}]}
  source: {height: "estimate (Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009): Ursus arctos horribilis)", mass: "estimate", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
- id: spectacled_bear
  name: "spectacled bear"
  wordnet: null
  synset: null
  imagenet: null
  species: bear
  morphology: {shoulder_height_m: 0.75, body_length_m: 1.01, leg_fraction: 0.46, head_length_m: 0.27, muzzle_ratio: 0.8, skull_width: 0.62, ear_type: round, ear_size: 0.2, tail_length_m: 0.081, tail_carriage: short, build: stocky, mass_kg: 120.0}
  coat: {length: medium, pattern: mask, colours: [{name: black, srgb: [0.06, 0.05, 0.05]}, {name: cream, srgb: [0.93, 0.87, 0.74]}]}
  source: {height: "estimate (Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009): Tremarctos ornatus)", mass: "estimate", proportions: "estimate", form: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)", coat: "Handbook of the Mammals of the World, Vol. 1: Carnivores (Wilson & Mittermeier, 2009)"}
