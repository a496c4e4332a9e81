# mat_woven: a square woven table mat, 11 x 11 cm, 5.5 mm thick, its edges bevelled all round
# (2 cm wide, 15 degrees) so a block pushed against it rides up onto it instead of catching an edge.
# A 4-segment revolve (a square frustum, turned 45 degrees to put its sides along x and y): the weave
# runs round it in concentric squares. It does not slide under a pushed block (its weight and a grippy
# back), so it is welded where it is put (base: fixed); its collider is its own convex hull.
category: mat
nouns:
- mat
- table mat
- woven mat
- placemat
adjectives:
- beige
- woven
- square
- flat
base: fixed
mass: 0.05
friction: [0.9, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.0]
      - [0.07778, 0.0]
      - [0.04950, 0.0055]
      - [0.0, 0.0055]
      segments: 4
  euler: [0, 0, 45]
  material:
    rgba: [0.82, 0.72, 0.5, 1]
    specular: 0.05
    shininess: 0.1
    texture: fabric
    seed: 11
    texrepeat: [4, 1]
    params:
      color: [0.82, 0.72, 0.5]
      weft: [0.66, 0.58, 0.4]
      threads: 16
collision:
- type: mesh
  of: 0
grasp: null
