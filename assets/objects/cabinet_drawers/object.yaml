# cabinet_drawers: a wooden cabinet with two drawers on slide joints; its front faces +y, handles are vertical bow handles
category: cabinet
nouns:
- cabinet
- chest of drawers
- drawer unit
- dresser
adjectives:
- wooden
- brown
- small
base: fixed
mass: 5.0
friction: [0.8, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.012, 0.3, 0.32]
      radius: 0.002
      segments: 2
  pos: [-0.184, 0.0, 0.16]
  material:
    rgba: [0.6, 0.42, 0.26, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 11
    params:
      planks: 1
      rings: 10.0
- mesh:
    rounded_box:
      size: [0.012, 0.3, 0.32]
      radius: 0.002
      segments: 2
  pos: [0.184, 0.0, 0.16]
  material:
    rgba: [0.6, 0.42, 0.26, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 11
    params:
      planks: 1
      rings: 10.0
- mesh:
    rounded_box:
      size: [0.38, 0.3, 0.012]
      radius: 0.002
      segments: 2
  pos: [0.0, 0.0, 0.314]
  material:
    rgba: [0.6, 0.42, 0.26, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 11
    params:
      planks: 1
      rings: 10.0
- mesh:
    rounded_box:
      size: [0.356, 0.288, 0.03]
      radius: 0.002
      segments: 2
  pos: [0.0, 0.006, 0.015]
  material:
    rgba: [0.6, 0.42, 0.26, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 11
    params:
      planks: 1
      rings: 10.0
- mesh:
    rounded_box:
      size: [0.356, 0.012, 0.308]
      radius: 0.002
      segments: 2
  pos: [0.0, -0.144, 0.154]
  material:
    rgba: [0.6, 0.42, 0.26, 1]
    specular: 0.3
    shininess: 0.4
    texture: wood
    seed: 11
    params:
      planks: 1
      rings: 10.0
collision:
- type: box
  size: [0.006, 0.15, 0.16]
  pos: [-0.184, 0.0, 0.16]
- type: box
  size: [0.006, 0.15, 0.16]
  pos: [0.184, 0.0, 0.16]
- type: box
  size: [0.19, 0.15, 0.006]
  pos: [0.0, 0.0, 0.314]
- type: box
  size: [0.178, 0.144, 0.015]
  pos: [0.0, 0.006, 0.015]
- type: box
  size: [0.178, 0.006, 0.154]
  pos: [0.0, -0.144, 0.154]
parts:
- name: drawer_bottom
  category: drawer
  pos: [0.0, 0.15, 0.03]
  joint:
    type: slide
    axis: [0, 1, 0]
    range: [0, 0.2]
    damping: 2.0
    frictionloss: 0.3
  mass: 0.5
  visual:
  - mesh:
      rounded_box:
        size: [0.374, 0.016, 0.133]
        radius: 0.003
        segments: 2
    pos: [0.0, 0.008, 0.0695]
    material:
      rgba: [0.55, 0.37, 0.22, 1]
      specular: 0.35
      shininess: 0.45
      texture: wood
      seed: 12
      params:
        planks: 1
  - mesh:
      rounded_box:
        size: [0.348, 0.26, 0.008]
        radius: 0.002
        segments: 2
    pos: [0.0, -0.13, 0.007]
    material:
      rgba: [0.7, 0.55, 0.38, 1]
      specular: 0.2
      shininess: 0.2
  - mesh:
      rounded_box:
        size: [0.008, 0.26, 0.0931]
        radius: 0.002
        segments: 2
    pos: [-0.17, -0.13, 0.0496]
    material:
      rgba: [0.7, 0.55, 0.38, 1]
      specular: 0.2
      shininess: 0.2
  - mesh:
      rounded_box:
        size: [0.008, 0.26, 0.0931]
        radius: 0.002
        segments: 2
    pos: [0.17, -0.13, 0.0496]
    material:
      rgba: [0.7, 0.55, 0.38, 1]
      specular: 0.2
      shininess: 0.2
  - mesh:
      rounded_box:
        size: [0.332, 0.008, 0.0931]
        radius: 0.002
        segments: 2
    pos: [0.0, -0.256, 0.0496]
    material:
      rgba: [0.7, 0.55, 0.38, 1]
      specular: 0.2
      shininess: 0.2
  - mesh:
      loft:
        spine:
        - [0.0, 0.012, 0.0295]
        - [0.0, 0.046, 0.0295]
        - [0.0, 0.055, 0.0325]
        - [0.0, 0.058, 0.0415]
        - [0.0, 0.058, 0.0975]
        - [0.0, 0.055, 0.1065]
        - [0.0, 0.046, 0.1095]
        - [0.0, 0.012, 0.1095]
        radii: [0.0045, 0.0045, 0.0055, 0.0065, 0.0065, 0.0055, 0.0045, 0.0045]
        sides: 14
    material:
      rgba: [0.75, 0.75, 0.78, 1]
      specular: 0.8
      shininess: 0.8
      texture: brushed_metal
  collision:
  - type: box
    size: [0.187, 0.008, 0.0665]
    pos: [0.0, 0.008, 0.0695]
  - type: box
    size: [0.174, 0.13, 0.004]
    pos: [0.0, -0.13, 0.007]
  - type: box
    size: [0.004, 0.13, 0.0466]
    pos: [-0.17, -0.13, 0.0496]
  - type: box
    size: [0.004, 0.13, 0.0466]
    pos: [0.17, -0.13, 0.0496]
  - type: box
    size: [0.166, 0.004, 0.0466]
    pos: [0.0, -0.256, 0.0496]
  - type: cylinder
    size: [0.0065, 0.034]
    pos: [0.0, 0.058, 0.0695]
  - type: box
    size: [0.0045, 0.0178, 0.0045]
    pos: [0.0, 0.0338, 0.034]
  - type: box
    size: [0.0045, 0.0178, 0.0045]
    pos: [0.0, 0.0338, 0.105]
- name: drawer_top
  category: drawer
  pos: [0.0, 0.15, 0.169]
  joint:
    type: slide
    axis: [0, 1, 0]
    range: [0, 0.2]
    damping: 2.0
    frictionloss: 0.3
  mass: 0.5
  visual:
  - mesh:
      rounded_box:
        size: [0.374, 0.016, 0.133]
        radius: 0.003
        segments: 2
    pos: [0.0, 0.008, 0.0695]
    material:
      rgba: [0.55, 0.37, 0.22, 1]
      specular: 0.35
      shininess: 0.45
      texture: wood
      seed: 12
      params:
        planks: 1
  - mesh:
      rounded_box:
        size: [0.348, 0.26, 0.008]
        radius: 0.002
        segments: 2
    pos: [0.0, -0.13, 0.007]
    material:
      rgba: [0.7, 0.55, 0.38, 1]
      specular: 0.2
      shininess: 0.2
  - mesh:
      rounded_box:
        size: [0.008, 0.26, 0.0931]
        radius: 0.002
        segments: 2
    pos: [-0.17, -0.13, 0.0496]
    material:
      rgba: [0.7, 0.55, 0.38, 1]
      specular: 0.2
      shininess: 0.2
  - mesh:
      rounded_box:
        size: [0.008, 0.26, 0.0931]
        radius: 0.002
        segments: 2
    pos: [0.17, -0.13, 0.0496]
    material:
      rgba: [0.7, 0.55, 0.38, 1]
      specular: 0.2
      shininess: 0.2
  - mesh:
      rounded_box:
        size: [0.332, 0.008, 0.0931]
        radius: 0.002
        segments: 2
    pos: [0.0, -0.256, 0.0496]
    material:
      rgba: [0.7, 0.55, 0.38, 1]
      specular: 0.2
      shininess: 0.2
  - mesh:
      loft:
        spine:
        - [0.0, 0.012, 0.0295]
        - [0.0, 0.046, 0.0295]
        - [0.0, 0.055, 0.0325]
        - [0.0, 0.058, 0.0415]
        - [0.0, 0.058, 0.0975]
        - [0.0, 0.055, 0.1065]
        - [0.0, 0.046, 0.1095]
        - [0.0, 0.012, 0.1095]
        radii: [0.0045, 0.0045, 0.0055, 0.0065, 0.0065, 0.0055, 0.0045, 0.0045]
        sides: 14
    material:
      rgba: [0.75, 0.75, 0.78, 1]
      specular: 0.8
      shininess: 0.8
      texture: brushed_metal
  collision:
  - type: box
    size: [0.187, 0.008, 0.0665]
    pos: [0.0, 0.008, 0.0695]
  - type: box
    size: [0.174, 0.13, 0.004]
    pos: [0.0, -0.13, 0.007]
  - type: box
    size: [0.004, 0.13, 0.0466]
    pos: [-0.17, -0.13, 0.0496]
  - type: box
    size: [0.004, 0.13, 0.0466]
    pos: [0.17, -0.13, 0.0496]
  - type: box
    size: [0.166, 0.004, 0.0466]
    pos: [0.0, -0.256, 0.0496]
  - type: cylinder
    size: [0.0065, 0.034]
    pos: [0.0, 0.058, 0.0695]
  - type: box
    size: [0.0045, 0.0178, 0.0045]
    pos: [0.0, 0.0338, 0.034]
  - type: box
    size: [0.0045, 0.0178, 0.0045]
    pos: [0.0, 0.0338, 0.105]
grasp: null
