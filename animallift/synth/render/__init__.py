"""CPU renderer: textured mesh + explicit strands (numpy/torch only, no GL).

    from animallift.synth.render.render import render, render_turntable, sample_lighting
    from animallift.synth.render.camera import Camera, sample_camera, turntable_cameras
    from animallift.synth.render.scene import Strands, RenderConfig, RenderResult
    from animallift.synth.render.background import make_background, BackgroundConfig

Modules: camera (pinhole + samplers + turntable), raster (z-buffer triangles, UV/texture lookup), shading
(hemisphere + key light + shadow map, Kajiya–Kay hair, ground shadows, sRGB), strands (ribbon splatting,
sorted front-to-back compositing), background (procedural / scikit-image CC0 photos / user photos),
scene (data types), render (the entry points). Frame: canonical (+X forward, +Y left, +Z up, metres, ground z = 0).
"""
