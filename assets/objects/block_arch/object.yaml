# block_arch: an arch block: a non-convex polygon extruded and bevelled
category: block
nouns:
- block
- arch
- bridge block
- toy block
- wooden block
adjectives:
- green
- wooden
- arched
base: free
mass: 0.05
friction: [1.0, 0.01, 0.001]
visual:
- mesh:
    extrude:
      polygon_xy:
      - [-0.035, 0.0]
      - [-0.017, 0.0]
      - [-0.015, 0.012]
      - [-0.008, 0.019]
      - [0.0, 0.021]
      - [0.008, 0.019]
      - [0.015, 0.012]
      - [0.017, 0.0]
      - [0.035, 0.0]
      - [0.035, 0.035]
      - [-0.035, 0.035]
      height: 0.035
      bevel: 0.0025
      bevel_segments: 2
  pos: [0, 0.0175, 0]
  euler: [90, 0, 0]
  material:
    rgba: [0.25, 0.6, 0.3, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 5
    params:
      color: [0.25, 0.6, 0.3]
      dark: [0.205, 0.492, 0.246]
      planks: 1
      rings: 12.0
collision:
- type: box
  size: [0.009, 0.0175, 0.0175]
  pos: [-0.026, 0, 0.0175]
- type: box
  size: [0.009, 0.0175, 0.0175]
  pos: [0.026, 0, 0.0175]
- type: box
  size: [0.017, 0.0175, 0.007]
  pos: [0, 0, 0.028]
grasp:
  axis: [0, 1, 0]
  width: 0.035
  point: [0, 0, 0.015]
