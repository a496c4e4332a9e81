# block_natural: a painted wooden toy block, 4 x 4 x 4 cm, bevelled edges
category: block
nouns:
- block
- cube
- toy block
- wooden block
adjectives:
- wooden
- natural
- plain
base: free
mass: 0.0547
friction: [1.0, 0.01, 0.001]
visual:
- mesh:
    rounded_box:
      size: [0.045, 0.045, 0.045]
      radius: 0.003
      segments: 3
  pos: [0, 0, 0.0225]
  material:
    rgba: [0.85, 0.68, 0.45, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 3
    params:
      color: [0.85, 0.68, 0.45]
      dark: [0.697, 0.5576, 0.369]
      planks: 1
      rings: 12.0
collision:
- type: box
  size: [0.0225, 0.0225, 0.0225]
  pos: [0, 0, 0.0225]
grasp:
  axis: [0, 1, 0]
  width: 0.045
  point: [0, 0, 0.0225]
