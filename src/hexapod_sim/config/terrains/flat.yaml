# Flat ground at z = 0 (docs/terrain_format.md).
name: flat
ground: {z: 0.0}
primitives: []
