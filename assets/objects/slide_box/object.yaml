# slide_box: a wooden box whose lid slides 0.12 m open along +x on a rail, lifted by a peg knob;
# written by generate.py beside it: edit that, not this
category: box
nouns: [box, pencil box, keepsake box]
adjectives: [wooden]
base: fixed
mass: 1.0
friction: [0.8, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.2, 0.13, 0.008]
      radius: 0.002
      segments: 2
  pos: [0.0, 0.0, 0.004]
  material: &id001
    rgba: [0.72, 0.52, 0.33, 1]
    specular: 0.25
    shininess: 0.35
    texture: wood
    seed: 57
    params:
      color: [0.72, 0.52, 0.33]
      dark: [0.52, 0.35, 0.2]
      planks: 1
      rings: 5.0
- mesh:
    rounded_box:
      size: [0.2, 0.01, 0.052]
      radius: 0.002
      segments: 2
  pos: [0.0, 0.06, 0.034]
  material: *id001
- mesh:
    rounded_box:
      size: [0.2, 0.01, 0.052]
      radius: 0.002
      segments: 2
  pos: [0.0, -0.06, 0.034]
  material: *id001
- mesh:
    rounded_box:
      size: [0.01, 0.11, 0.052]
      radius: 0.002
      segments: 2
  pos: [0.095, 0.0, 0.034]
  material: *id001
- mesh:
    rounded_box:
      size: [0.01, 0.11, 0.052]
      radius: 0.002
      segments: 2
  pos: [-0.095, 0.0, 0.034]
  material: *id001
- mesh:
    rounded_box:
      size: [0.18, 0.11, 0.001]
      radius: 0.0004
      segments: 2
  pos: [0.0, 0.0, 0.0085]
  material:
    rgba: [0.35, 0.12, 0.12, 1]
    specular: 0.05
    shininess: 0.05
collision:
- type: box
  size: [0.1, 0.065, 0.004]
  pos: [0.0, 0.0, 0.004]
- type: box
  size: [0.1, 0.005, 0.026]
  pos: [0.0, 0.06, 0.034]
- type: box
  size: [0.1, 0.005, 0.026]
  pos: [0.0, -0.06, 0.034]
- type: box
  size: [0.005, 0.055, 0.026]
  pos: [0.095, 0.0, 0.034]
- type: box
  size: [0.005, 0.055, 0.026]
  pos: [-0.095, 0.0, 0.034]
parts:
- name: lid
  category: lid
  pos: [0.0, 0.0, 0.06]
  joint:
    type: slide
    axis: [1, 0, 0]
    range: [0.0, 0.12]
    damping: 3.0
    frictionloss: 0.5
    armature: 0.01
  mass: 0.1
  visual:
  - mesh:
      rounded_box:
        size: [0.2, 0.13, 0.008]
        radius: 0.002
        segments: 2
    pos: [0.0, 0.0, 0.004]
    material:
      rgba: [0.8, 0.63, 0.42, 1]
      specular: 0.3
      shininess: 0.4
      texture: wood
      seed: 58
      params:
        color: [0.8, 0.63, 0.42]
        dark: [0.6, 0.44, 0.27]
        planks: 1
        rings: 4.0
  - mesh:
      revolve:
        profile_rz:
        - [0.0, 0.007]
        - [0.011, 0.007]
        - [0.011, 0.047]
        - [0.013, 0.049]
        - [0.012, 0.053]
        - [0.0, 0.053]
        segments: 32
    pos: [-0.065, 0.0, 0.0]
    material:
      rgba: [0.25, 0.16, 0.1, 1]
      specular: 0.4
      shininess: 0.5
  collision:
  - type: box
    size: [0.1, 0.065, 0.004]
    pos: [0.0, 0.0, 0.004]
  - type: cylinder
    size: [0.012, 0.0265]
    pos: [-0.065, 0.0, 0.0265]
grasp: null
