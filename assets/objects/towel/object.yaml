# towel: a cotton dish towel folded in four (5 x 10.5 x 3.2 cm): an extruded side profile with two
# rounded folds on one side and the hemmed edges of its four layers on the other, two woven stripes near
# its ends (pieces along its length; the first is the main cloth a tint recolours), under a box collider
# a parallel gripper holds by friction (wipe_table's towel: the wipe skill grasps it across its width)
category: towel
nouns:
- dish towel
- towel
- tea towel
- kitchen towel
- cloth
adjectives:
- red
- cotton
- folded
- soft
- striped
base: free
mass: 0.08
friction: [1.0, 0.01, 0.001]
condim: 4
visual:
- mesh:
    extrude:
      polygon_xy: &profile
      - [-0.022, 0.0]
      - [0.017, 0.0]
      - [0.021, 0.0011]
      - [0.0239, 0.004]
      - [0.025, 0.008]
      - [0.0239, 0.012]
      - [0.021, 0.0149]
      - [0.017, 0.016]
      - [0.0209, 0.0171]
      - [0.0237, 0.02]
      - [0.0248, 0.024]
      - [0.0237, 0.028]
      - [0.0209, 0.0309]
      - [0.017, 0.032]
      - [0.013, 0.0315]
      - [0.0081, 0.0318]
      - [0.0033, 0.032]
      - [-0.0016, 0.032]
      - [-0.0064, 0.0319]
      - [-0.0113, 0.0316]
      - [-0.0161, 0.0313]
      - [-0.021, 0.0309]
      - [-0.023, 0.0314]
      - [-0.0247, 0.0295]
      - [-0.025, 0.028]
      - [-0.0247, 0.0265]
      - [-0.023, 0.0246]
      - [-0.0218, 0.0234]
      - [-0.0235, 0.0215]
      - [-0.0238, 0.02]
      - [-0.0235, 0.0185]
      - [-0.0218, 0.0166]
      - [-0.0226, 0.0154]
      - [-0.0243, 0.0135]
      - [-0.0246, 0.012]
      - [-0.0243, 0.0105]
      - [-0.0226, 0.0086]
      - [-0.0215, 0.0074]
      - [-0.0232, 0.0055]
      - [-0.0235, 0.004]
      - [-0.0232, 0.0025]
      - [-0.0215, 0.0006]
      height: 0.063
      bevel: 0.0004
      bevel_segments: 1
  pos: [0, 0.0315, 0]
  euler: [90, 0, 0]
  material:
    rgba: [0.75, 0.2, 0.18, 1]
    specular: 0.02
    shininess: 0.05
    texture: fabric
    texrepeat: [2, 2]
    params:
      color: [0.75, 0.2, 0.18]
      weft: [0.9, 0.26, 0.23]
      threads: 40
- mesh:
    extrude:
      polygon_xy: *profile
      height: 0.014
      bevel: 0.0004
      bevel_segments: 1
  pos: [0, 0.0525, 0]
  euler: [90, 0, 0]
  material:
    rgba: [0.75, 0.2, 0.18, 1]
    specular: 0.02
    shininess: 0.05
    texture: fabric
    texrepeat: [2, 2]
    params:
      color: [0.75, 0.2, 0.18]
      weft: [0.9, 0.26, 0.23]
      threads: 40
- mesh:
    extrude:
      polygon_xy: *profile
      height: 0.014
      bevel: 0.0004
      bevel_segments: 1
  pos: [0, -0.0385, 0]
  euler: [90, 0, 0]
  material:
    rgba: [0.75, 0.2, 0.18, 1]
    specular: 0.02
    shininess: 0.05
    texture: fabric
    texrepeat: [2, 2]
    params:
      color: [0.75, 0.2, 0.18]
      weft: [0.9, 0.26, 0.23]
      threads: 40
- mesh:
    extrude:
      polygon_xy: *profile
      height: 0.007
      bevel: 0.0004
      bevel_segments: 1
  pos: [0, 0.0385, 0]
  euler: [90, 0, 0]
  material:
    rgba: [0.93, 0.91, 0.86, 1]
    specular: 0.02
    shininess: 0.05
    texture: fabric
    texrepeat: [2, 2]
    params:
      color: [0.93, 0.91, 0.86]
      weft: [0.86, 0.84, 0.78]
      threads: 40
- mesh:
    extrude:
      polygon_xy: *profile
      height: 0.007
      bevel: 0.0004
      bevel_segments: 1
  pos: [0, -0.0315, 0]
  euler: [90, 0, 0]
  material:
    rgba: [0.93, 0.91, 0.86, 1]
    specular: 0.02
    shininess: 0.05
    texture: fabric
    texrepeat: [2, 2]
    params:
      color: [0.93, 0.91, 0.86]
      weft: [0.86, 0.84, 0.78]
      threads: 40
collision:
- type: box
  size: [0.025, 0.0525, 0.016]
  pos: [0, 0, 0.016]
grasp:
  axis: [1, 0, 0]
  width: 0.05
  point: [0, 0, 0.016]
