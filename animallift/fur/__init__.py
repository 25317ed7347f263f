"""Strand rebuild: UV fur maps → explicit guide strands on a mesh.

strand_rebuild.rebuild_strands / root_skin_weights / Strands; uv_lookup.uv_cell_lookup (reference rasteriser).
"""
