# block_blue: a painted wooden toy block, 7 x 4 x 4 cm, bevelled edges
category: block
nouns:
- block
- brick
- toy block
- wooden block
adjectives:
- blue
- wooden
- long
- rectangular
base: free
mass: 0.0515
friction: [1.0, 0.01, 0.001]
visual:
- mesh:
    rounded_box:
      size: [0.07, 0.035, 0.035]
      radius: 0.003
      segments: 3
  pos: [0, 0, 0.0175]
  material:
    rgba: [0.15, 0.3, 0.72, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 2
    params:
      color: [0.15, 0.3, 0.72]
      dark: [0.123, 0.246, 0.5904]
      planks: 1
      rings: 12.0
collision:
- type: box
  size: [0.035, 0.0175, 0.0175]
  pos: [0, 0, 0.0175]
grasp:
  axis: [0, 1, 0]
  width: 0.035
  point: [0, 0, 0.0175]
