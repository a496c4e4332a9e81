# mat_woven: a square woven table mat, 11 x 11 cm, 2 mm thick, lying flat on the table.
# It does not slide under what is pushed onto it (its weight and a grippy back), so it is welded where
# it is put (base: fixed). Its collider is a thin box whose top is flush with the table top: a block
# pushed onto it slides on as onto soft cloth that gives under it, instead of catching a 2 mm step.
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
mass: 0.03
friction: [0.9, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.11, 0.11, 0.002]
      radius: 0.0008
      segments: 2
  pos: [0, 0, 0.001]
  material:
    rgba: [0.82, 0.72, 0.5, 1]
    specular: 0.05
    shininess: 0.1
    texture: fabric
    seed: 11
    params:
      color: [0.82, 0.72, 0.5]
      weft: [0.66, 0.58, 0.4]
      threads: 20
collision:
- type: box
  size: [0.055, 0.055, 0.0005]
  pos: [0, 0, -0.0005]
grasp: null
