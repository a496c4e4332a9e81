# cabinet_door: a cupboard with a door on a hinge at its left edge (opens outwards, +y), a shelf inside
category: cabinet
nouns:
- cabinet
- cupboard
- kitchen cabinet
adjectives:
- white
- wooden
- grey
- painted
- blue door
base: fixed
mass: 6.0
friction: [0.8, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.012, 0.3, 0.38]
      radius: 0.002
      segments: 2
  pos: [-0.154, 0.0, 0.19]
  material:
    rgba: [0.93, 0.91, 0.86, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 21
    params:
      color: [0.93, 0.9, 0.84]
      dark: [0.86, 0.83, 0.77]
      planks: 1
      rings: 10.0
- mesh:
    rounded_box:
      size: [0.012, 0.3, 0.38]
      radius: 0.002
      segments: 2
  pos: [0.154, 0.0, 0.19]
  material:
    rgba: [0.93, 0.91, 0.86, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 21
    params:
      color: [0.93, 0.9, 0.84]
      dark: [0.86, 0.83, 0.77]
      planks: 1
      rings: 10.0
- mesh:
    rounded_box:
      size: [0.32, 0.3, 0.012]
      radius: 0.002
      segments: 2
  pos: [0.0, 0.0, 0.374]
  material:
    rgba: [0.93, 0.91, 0.86, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 21
    params:
      color: [0.93, 0.9, 0.84]
      dark: [0.86, 0.83, 0.77]
      planks: 1
      rings: 10.0
- mesh:
    rounded_box:
      size: [0.296, 0.288, 0.03]
      radius: 0.002
      segments: 2
  pos: [0.0, 0.006, 0.015]
  material:
    rgba: [0.93, 0.91, 0.86, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 21
    params:
      color: [0.93, 0.9, 0.84]
      dark: [0.86, 0.83, 0.77]
      planks: 1
      rings: 10.0
- mesh:
    rounded_box:
      size: [0.296, 0.012, 0.368]
      radius: 0.002
      segments: 2
  pos: [0.0, -0.144, 0.184]
  material:
    rgba: [0.93, 0.91, 0.86, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 21
    params:
      color: [0.93, 0.9, 0.84]
      dark: [0.86, 0.83, 0.77]
      planks: 1
      rings: 10.0
- mesh:
    rounded_box:
      size: [0.296, 0.268, 0.01]
      radius: 0.002
      segments: 2
  pos: [0.0, -0.004, 0.205]
  material:
    rgba: [0.93, 0.91, 0.86, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 21
    params:
      color: [0.93, 0.9, 0.84]
      dark: [0.86, 0.83, 0.77]
      planks: 1
      rings: 10.0
collision:
- type: box
  size: [0.006, 0.15, 0.19]
  pos: [-0.154, 0.0, 0.19]
- type: box
  size: [0.006, 0.15, 0.19]
  pos: [0.154, 0.0, 0.19]
- type: box
  size: [0.16, 0.15, 0.006]
  pos: [0.0, 0.0, 0.374]
- type: box
  size: [0.148, 0.144, 0.015]
  pos: [0.0, 0.006, 0.015]
- type: box
  size: [0.148, 0.006, 0.184]
  pos: [0.0, -0.144, 0.184]
- type: box
  size: [0.148, 0.134, 0.005]
  pos: [0.0, -0.004, 0.205]
parts:
- name: door
  category: door
  pos: [-0.16, 0.15, 0.03]
  joint:
    type: hinge
    axis: [0, 0, 1]
    range: [0, 110]
    damping: 0.15
    frictionloss: 0.05
  mass: 0.6
  visual:
  - mesh:
      rounded_box:
        size: [0.317, 0.016, 0.347]
        radius: 0.003
        segments: 2
    pos: [0.16, 0.008, 0.1735]
    material:
      rgba: [0.38, 0.5, 0.6, 1]
      specular: 0.35
      shininess: 0.45
      texture: wood
      seed: 22
      params:
        color: [0.38, 0.5, 0.6]
        dark: [0.3, 0.4, 0.5]
        planks: 1
  - mesh:
      rounded_box:
        size: [0.267, 0.004, 0.297]
        radius: 0.0015
        segments: 2
    pos: [0.16, 0.017, 0.1735]
    material:
      rgba: [0.38, 0.5, 0.6, 1]
      specular: 0.35
      shininess: 0.45
      texture: wood
      seed: 22
      params:
        color: [0.38, 0.5, 0.6]
        dark: [0.3, 0.4, 0.5]
        planks: 1
  - mesh:
      loft:
        spine:
        - [0.272, 0.012, 0.1335]
        - [0.272, 0.046, 0.1335]
        - [0.272, 0.055, 0.1365]
        - [0.272, 0.058, 0.1455]
        - [0.272, 0.058, 0.2015]
        - [0.272, 0.055, 0.2105]
        - [0.272, 0.046, 0.2135]
        - [0.272, 0.012, 0.2135]
        radii: [0.0045, 0.0045, 0.0055, 0.0065, 0.0065, 0.0055, 0.0045, 0.0045]
        sides: 14
    material:
      rgba: [0.75, 0.75, 0.78, 1]
      specular: 0.8
      shininess: 0.8
      texture: brushed_metal
  collision:
  - type: box
    size: [0.1585, 0.008, 0.1735]
    pos: [0.16, 0.008, 0.1735]
  - type: cylinder
    size: [0.0065, 0.034]
    pos: [0.272, 0.058, 0.1735]
  - type: box
    size: [0.0045, 0.0178, 0.0045]
    pos: [0.272, 0.0338, 0.138]
  - type: box
    size: [0.0045, 0.0178, 0.0045]
    pos: [0.272, 0.0338, 0.209]
grasp: null
