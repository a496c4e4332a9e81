# tray: a wooden serving tray: a floor and four walls
category: tray
nouns:
- tray
- serving tray
- wooden tray
adjectives:
- wooden
- brown
- rectangular
- flat
base: free
mass: 0.8
friction: [0.8, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.34, 0.24, 0.008]
      radius: 0.003
      segments: 2
  pos: [0, 0, 0.004]
  material:
    rgba: [0.55, 0.36, 0.2, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 7
    params:
      planks: 3
- mesh:
    rounded_box:
      size: [0.34, 0.008, 0.035]
      radius: 0.003
      segments: 2
  pos: [0, 0.116, 0.0175]
  material:
    rgba: [0.55, 0.36, 0.2, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 7
    params:
      planks: 3
- mesh:
    rounded_box:
      size: [0.34, 0.008, 0.035]
      radius: 0.003
      segments: 2
  pos: [0, -0.116, 0.0175]
  material:
    rgba: [0.55, 0.36, 0.2, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 7
    params:
      planks: 3
- mesh:
    rounded_box:
      size: [0.008, 0.22499999999999998, 0.035]
      radius: 0.003
      segments: 2
  pos: [0.166, 0, 0.0175]
  material:
    rgba: [0.55, 0.36, 0.2, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 7
    params:
      planks: 3
- mesh:
    rounded_box:
      size: [0.008, 0.22499999999999998, 0.035]
      radius: 0.003
      segments: 2
  pos: [-0.166, 0, 0.0175]
  material:
    rgba: [0.55, 0.36, 0.2, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 7
    params:
      planks: 3
collision:
- type: box
  size: [0.17, 0.12, 0.004]
  pos: [0.0, 0.0, 0.004]
- type: box
  size: [0.17, 0.004, 0.0175]
  pos: [0.0, 0.116, 0.0175]
- type: box
  size: [0.17, 0.004, 0.0175]
  pos: [0.0, -0.116, 0.0175]
- type: box
  size: [0.004, 0.12, 0.0175]
  pos: [0.166, 0.0, 0.0175]
- type: box
  size: [0.004, 0.12, 0.0175]
  pos: [-0.166, 0.0, 0.0175]
grasp: null
container:
  floor: [0, 0, 0.008]
  half: [0.142, 0.092]
