# block_triangle: a triangular roof block, extruded and bevelled
category: block
nouns:
- block
- triangle
- roof block
- toy block
- wooden block
adjectives:
- yellow
- wooden
- triangular
base: free
mass: 0.05
friction: [1.0, 0.01, 0.001]
visual:
- mesh:
    extrude:
      polygon_xy:
      - [-0.03, 0.0]
      - [0.03, 0.0]
      - [0.0, 0.035]
      height: 0.035
      bevel: 0.0025
      bevel_segments: 2
  pos: [0, 0.0175, 0]
  euler: [90, 0, 0]
  material:
    rgba: [0.95, 0.78, 0.15, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 4
    params:
      color: [0.95, 0.78, 0.15]
      dark: [0.779, 0.6396, 0.123]
      planks: 1
      rings: 12.0
collision:
- type: box
  size: [0.0215, 0.0175, 0.0088]
  pos: [0, 0, 0.0088]
- type: box
  size: [0.0125, 0.0175, 0.0088]
  pos: [0, 0, 0.0262]
grasp:
  axis: [0, 1, 0]
  width: 0.035
  point: [0, 0, 0.015]
