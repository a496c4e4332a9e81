# block_red: a painted wooden toy block, 4 x 4 x 4 cm, bevelled edges
category: block
nouns:
- block
- cube
- toy block
- wooden block
adjectives:
- red
- wooden
- square
base: free
mass: 0.0384
friction: [1.0, 0.01, 0.001]
visual:
- mesh:
    rounded_box:
      size: [0.04, 0.04, 0.04]
      radius: 0.003
      segments: 3
  pos: [0, 0, 0.02]
  material:
    rgba: [0.8, 0.15, 0.12, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 1
    params:
      color: [0.8, 0.15, 0.12]
      dark: [0.656, 0.123, 0.0984]
      planks: 1
      rings: 12.0
collision:
- type: box
  size: [0.02, 0.02, 0.02]
  pos: [0, 0, 0.02]
grasp:
  axis: [0, 1, 0]
  width: 0.04
  point: [0, 0, 0.02]
