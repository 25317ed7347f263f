"""Reading the animal in a photo: the frozen ImageNet classifier, its species and breed readings."""
