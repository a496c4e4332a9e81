# peg_triangle: a triangular wooden peg of a shape sorter (an upright equilateral prism, 47 mm sides,
# 65 mm tall, bevelled); it fits peg_board's triangular hole
category: peg
nouns:
- peg
- triangular peg
- triangle peg
- wooden peg
adjectives:
- yellow
- wooden
- triangular
base: free
mass: 0.035
friction: [1.0, 0.01, 0.001]
condim: 4
visual:
- mesh:
    extrude:
      polygon_xy:
      - [0.0, 0.027]
      - [-0.023383, -0.0135]
      - [0.023383, -0.0135]
      height: 0.065
      bevel: 0.0015
      bevel_segments: 2
  material:
    rgba: [0.95, 0.75, 0.15, 1]
    specular: 0.35
    shininess: 0.4
    texture: wood
    seed: 33
    params:
      color: [0.95, 0.75, 0.15]
      dark: [0.75, 0.58, 0.11]
      planks: 1
      rings: 6.0
collision:
- type: mesh
  of: 0
grasp: null
