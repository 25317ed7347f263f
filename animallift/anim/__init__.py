"""Motion for the rigged asset: procedural clips (gaits, transitions, idle) and SMAL pose sequences.

clips.Clip / clips.make_clip / clips.CLIP_NAMES   a named, seeded, deterministic SMAL-format animation
gaits                                             walk, trot, gallop cycles (loopable, root motion)
transitions                                       sit-down, lie-down, idle
smal_io.load_smal_poses                           read a SMAL pose file (.npz) with one-line input errors
"""
