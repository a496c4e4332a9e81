# coaster_felt: a round felt coaster, 10 cm across, 5.5 mm thick, its edge bevelled (1.8 cm wide, 17
# degrees) so a block pushed against it rides up onto it instead of catching an edge. It does not slide
# under a pushed block (its weight and the felt's grip), so it is welded where it is put (base: fixed);
# its collider is its own convex hull.
category: coaster
nouns:
- coaster
- felt coaster
- drink coaster
adjectives:
- grey
- felt
- round
- flat
base: fixed
mass: 0.02
friction: [0.9, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.0]
      - [0.05, 0.0]
      - [0.032, 0.0055]
      - [0.0, 0.0055]
      segments: 72
  material:
    rgba: [0.55, 0.55, 0.55, 1]
    specular: 0.03
    shininess: 0.05
    texture: fabric
    seed: 12
    params:
      color: [0.55, 0.55, 0.55]
      weft: [0.5, 0.5, 0.5]
      threads: 96
collision:
- type: mesh
  of: 0
grasp: null
