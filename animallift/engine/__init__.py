"""The pipeline engine: pipeline.yaml -> validated spec -> per-stage cache keys -> dask graph -> artifacts.

Reading order: :mod:`.stage` (how a stage is declared, the registry), :mod:`.spec` (pipeline.yaml),
:mod:`.keys` (what a cache key hashes), :mod:`.plan` (compute / cached / skip per stage), :mod:`.graph`
(the dask graph and schedulers), :mod:`.store` + :mod:`.codecs` (artifacts on disk; the store's marker and
what may be deleted), :mod:`.owner` (who made a temporary folder: leftovers of killed runs), :mod:`.runner`
(the library call behind ``pipeline run``; publishing to OUT without touching user files), :mod:`.explain`
(why a stage reruns), :mod:`.viz` (DAG pictures).
The engine never imports torch or domain code; stage modules are imported by registry name, lazily.
Nothing is imported here, so ``import animallift.engine.spec`` stays cheap.
"""
