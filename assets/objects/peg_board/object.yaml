# peg_board: a square wooden board with a round hole lined by a brass collar; the peg goes in it
category: board
nouns:
- peg board
- board
- hole
adjectives:
- wooden
- square
base: fixed
mass: 0.5
friction: [0.8, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.14, 0.054, 0.03]
      radius: 0.0015
      segments: 2
  pos: [0.0, 0.043, 0.015]
  material:
    rgba: [0.78, 0.62, 0.42, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 41
    params:
      planks: 1
- mesh:
    rounded_box:
      size: [0.14, 0.054, 0.03]
      radius: 0.0015
      segments: 2
  pos: [0.0, -0.043, 0.015]
  material:
    rgba: [0.78, 0.62, 0.42, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 41
    params:
      planks: 1
- mesh:
    rounded_box:
      size: [0.054, 0.032, 0.03]
      radius: 0.0015
      segments: 2
  pos: [0.043, 0.0, 0.015]
  material:
    rgba: [0.78, 0.62, 0.42, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 41
    params:
      planks: 1
- mesh:
    rounded_box:
      size: [0.054, 0.032, 0.03]
      radius: 0.0015
      segments: 2
  pos: [-0.043, 0.0, 0.015]
  material:
    rgba: [0.78, 0.62, 0.42, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 41
    params:
      planks: 1
- mesh:
    revolve:
      profile_rz:
      - [0.016, 0.0295]
      - [0.026, 0.0295]
      - [0.026, 0.0315]
      - [0.0245, 0.033]
      - [0.017, 0.033]
      - [0.016, 0.032]
      - [0.016, 0.0295]
      segments: 48
  material:
    rgba: [0.8, 0.65, 0.3, 1]
    specular: 0.9
    shininess: 0.9
- mesh:
    revolve:
      profile_rz:
      - [0.016, 0.001]
      - [0.0168, 0.001]
      - [0.0168, 0.028999999999999998]
      - [0.016, 0.028999999999999998]
      - [0.016, 0.001]
      segments: 48
  material:
    rgba: [0.25, 0.2, 0.15, 1]
    specular: 0.1
    shininess: 0.1
collision:
- type: box
  size: [0.07, 0.027, 0.015]
  pos: [0.0, 0.043, 0.015]
- type: box
  size: [0.07, 0.027, 0.015]
  pos: [0.0, -0.043, 0.015]
- type: box
  size: [0.027, 0.016, 0.015]
  pos: [0.043, 0.0, 0.015]
- type: box
  size: [0.027, 0.016, 0.015]
  pos: [-0.043, 0.0, 0.015]
grasp: null
container:
  floor: [0, 0, 0]
  half: [0.014, 0.014]
