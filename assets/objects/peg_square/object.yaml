# peg_square: a square wooden peg of a shape sorter, 27 mm across, 65 mm tall, bevelled edges; it fits
# peg_board's square hole
category: peg
nouns:
- peg
- square peg
- wooden peg
adjectives:
- blue
- wooden
- square
base: free
mass: 0.04
friction: [1.0, 0.01, 0.001]
condim: 4
visual:
- mesh:
    rounded_box:
      size: [0.027, 0.027, 0.065]
      radius: 0.0015
      segments: 2
  pos: [0, 0, 0.0325]
  material:
    rgba: [0.15, 0.35, 0.8, 1]
    specular: 0.35
    shininess: 0.4
    texture: wood
    seed: 32
    params:
      color: [0.15, 0.35, 0.8]
      dark: [0.11, 0.26, 0.6]
      planks: 1
      rings: 6.0
collision:
- type: box
  size: [0.0135, 0.0135, 0.0325]
  pos: [0, 0, 0.0325]
grasp:
  axis: [1, 0, 0]
  width: 0.027
  point: [0, 0, 0.05]
