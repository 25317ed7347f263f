"""The coat of the animal in a photo, as a UV texture in the canonical layout."""
