"""The canonical quadruped: one topology, one UV layout, one SMAL-order rig, a shape space."""
