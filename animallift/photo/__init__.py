"""Reading the animal in a real photo: its mask (:mod:`.mask`), the classifier's species CAM (:mod:`.cam`),
its coat colours (:mod:`.coat_colour`, :mod:`.colour`) and inspection sheets (:mod:`.sheet`). Pure domain code:
nothing here imports the pipeline engine. API: docs/photo_api.md."""
