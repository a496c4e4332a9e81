# coaster_felt: a round felt coaster, 10 cm across, 2.5 mm thick, lying flat on the table.
# It does not slide under what is pushed onto it (its weight and the felt's grip), so it is welded where
# it is put (base: fixed). Its collider is a thin disc whose top is flush with the table top: a block
# pushed onto it slides on as onto felt that gives under it, instead of catching a 2.5 mm step.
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
      - [0.0488, 0.0]
      - [0.0498, 0.0006]
      - [0.05, 0.00125]
      - [0.0498, 0.0019]
      - [0.0488, 0.0025]
      - [0.0, 0.0025]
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
- type: cylinder
  size: [0.05, 0.0005]
  pos: [0, 0, -0.0005]
grasp: null
