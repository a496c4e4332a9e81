# mixer_tap: a chrome single-lever mixer tap, the lever (knob 0.095 m out) on a vertical hinge at the
# column's top, +-100 deg; written by generate.py beside it: edit that, not this
category: tap
nouns: [tap, faucet, mixer tap]
adjectives: [chrome, metal]
base: fixed
mass: 1.0
friction: [0.8, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.0]
      - [0.05, 0.0]
      - [0.05, 0.008]
      - [0.046, 0.012]
      - [0.0, 0.012]
      segments: 40
  material:
    rgba: [0.55, 0.56, 0.58, 1]
    specular: 0.6
    shininess: 0.6
    texture: brushed_metal
    params:
      color: [0.55, 0.56, 0.58]
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.011]
      - [0.02, 0.011]
      - [0.02, 0.099]
      - [0.019, 0.1]
      - [0.0, 0.1]
      segments: 40
  material: &id001
    rgba: [0.8, 0.81, 0.84, 1]
    specular: 0.9
    shininess: 0.9
    reflectance: 0.2
    texture: brushed_metal
    params:
      color: [0.8, 0.81, 0.84]
- mesh:
    loft:
      spine:
      - [-0.016, 0.0, 0.075]
      - [-0.045, 0.0, 0.079]
      - [-0.07, 0.0, 0.075]
      - [-0.085, 0.0, 0.06]
      - [-0.089, 0.0, 0.045]
      radii: [0.011, 0.01, 0.009, 0.0085, 0.0085]
      sides: 20
  material: *id001
collision:
- type: cylinder
  size: [0.05, 0.006]
  pos: [0.0, 0.0, 0.006]
- type: cylinder
  size: [0.02, 0.05]
  pos: [0.0, 0.0, 0.05]
- type: box
  size: [0.0345, 0.01, 0.02]
  pos: [-0.0545, 0.0, 0.063]
parts:
- name: lever
  category: lever
  pos: [0.0, 0.0, 0.1]
  joint:
    type: hinge
    axis: [0, 0, 1]
    range: [-100.0, 100.0]
    damping: 0.3
    frictionloss: 0.05
    armature: 0.002
  mass: 0.08
  visual:
  - mesh:
      revolve:
        profile_rz:
        - [0.0, 0.0]
        - [0.022, 0.0]
        - [0.022, 0.014]
        - [0.02, 0.016]
        - [0.0, 0.016]
        segments: 40
    material: *id001
  - mesh:
      rounded_box:
        size: [0.084, 0.014, 0.01]
        radius: 0.003
        segments: 2
    pos: [0.053, 0.0, 0.005]
    material: *id001
  - mesh:
      revolve:
        profile_rz:
        - [0.0, 0.0]
        - [0.011, 0.0]
        - [0.011, 0.041]
        - [0.009, 0.043]
        - [0.0, 0.043]
        segments: 40
    pos: [0.095, 0.0, 0.0]
    material: *id001
  - mesh:
      revolve:
        profile_rz:
        - [0.0, 0.043]
        - [0.012, 0.043]
        - [0.012, 0.052]
        - [0.009, 0.055]
        - [0.0, 0.055]
        segments: 40
    pos: [0.095, 0.0, 0.0]
    material:
      rgba: [0.12, 0.12, 0.13, 1]
      specular: 0.1
      shininess: 0.1
  collision:
  - type: cylinder
    size: [0.022, 0.008]
    pos: [0.0, 0.0, 0.008]
  - type: box
    size: [0.042, 0.007, 0.005]
    pos: [0.053, 0.0, 0.005]
  - type: cylinder
    size: [0.012, 0.0275]
    pos: [0.095, 0.0, 0.0275]
grasp: null
