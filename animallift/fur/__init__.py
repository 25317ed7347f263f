"""Strand rebuild: UV fur maps -> explicit guide strands on a mesh."""
