# button_panel: three domed push buttons (red, green, blue) on springs (slide joints) in chrome bezels on a metal panel
category: button panel
nouns:
- button panel
- control panel
- buttons
- switch box
adjectives:
- grey
- metal
base: fixed
mass: 1.0
friction: [0.8, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.22, 0.09, 0.035]
      radius: 0.006
      segments: 2
  pos: [0.0, 0.0, 0.0175]
  material:
    rgba: [0.22, 0.23, 0.25, 1]
    specular: 0.5
    shininess: 0.5
    texture: brushed_metal
    params:
      color: [0.3, 0.31, 0.33]
- mesh:
    revolve:
      profile_rz:
      - [0.0185, 0.034]
      - [0.024, 0.034]
      - [0.0245, 0.036500000000000005]
      - [0.023, 0.038500000000000006]
      - [0.0185, 0.038500000000000006]
      - [0.0185, 0.034]
      segments: 40
  pos: [-0.065, 0, 0]
  material:
    rgba: [0.8, 0.8, 0.82, 1]
    specular: 0.9
    shininess: 0.9
- mesh:
    revolve:
      profile_rz:
      - [0.0185, 0.034]
      - [0.024, 0.034]
      - [0.0245, 0.036500000000000005]
      - [0.023, 0.038500000000000006]
      - [0.0185, 0.038500000000000006]
      - [0.0185, 0.034]
      segments: 40
  pos: [0, 0, 0]
  material:
    rgba: [0.8, 0.8, 0.82, 1]
    specular: 0.9
    shininess: 0.9
- mesh:
    revolve:
      profile_rz:
      - [0.0185, 0.034]
      - [0.024, 0.034]
      - [0.0245, 0.036500000000000005]
      - [0.023, 0.038500000000000006]
      - [0.0185, 0.038500000000000006]
      - [0.0185, 0.034]
      segments: 40
  pos: [0.065, 0, 0]
  material:
    rgba: [0.8, 0.8, 0.82, 1]
    specular: 0.9
    shininess: 0.9
collision:
- type: box
  size: [0.11, 0.045, 0.0175]
  pos: [0.0, 0.0, 0.0175]
parts:
- name: button_red
  category: button
  pos: [-0.065, 0, 0.035]
  joint:
    type: slide
    axis: [0, 0, 1]
    range: [-0.008, 0]
    stiffness: 300.0
    damping: 8.0
    armature: 0.5
  mass: 0.01
  visual:
  - mesh:
      revolve:
        profile_rz:
        - [0, -0.012]
        - [0.016, -0.012]
        - [0.016, 0.0055]
        - [0.0155, 0.0075]
        - [0.013, 0.0095]
        - [0.008, 0.0108]
        - [0, 0.0112]
        segments: 40
    material:
      rgba: [0.8, 0.12, 0.1, 1]
      specular: 0.7
      shininess: 0.8
  collision:
  - type: cylinder
    size: [0.016, 0.005]
    pos: [0, 0, 0.006]
- name: button_green
  category: button
  pos: [0, 0, 0.035]
  joint:
    type: slide
    axis: [0, 0, 1]
    range: [-0.008, 0]
    stiffness: 300.0
    damping: 8.0
    armature: 0.5
  mass: 0.01
  visual:
  - mesh:
      revolve:
        profile_rz:
        - [0, -0.012]
        - [0.016, -0.012]
        - [0.016, 0.0055]
        - [0.0155, 0.0075]
        - [0.013, 0.0095]
        - [0.008, 0.0108]
        - [0, 0.0112]
        segments: 40
    material:
      rgba: [0.15, 0.6, 0.2, 1]
      specular: 0.7
      shininess: 0.8
  collision:
  - type: cylinder
    size: [0.016, 0.005]
    pos: [0, 0, 0.006]
- name: button_blue
  category: button
  pos: [0.065, 0, 0.035]
  joint:
    type: slide
    axis: [0, 0, 1]
    range: [-0.008, 0]
    stiffness: 300.0
    damping: 8.0
    armature: 0.5
  mass: 0.01
  visual:
  - mesh:
      revolve:
        profile_rz:
        - [0, -0.012]
        - [0.016, -0.012]
        - [0.016, 0.0055]
        - [0.0155, 0.0075]
        - [0.013, 0.0095]
        - [0.008, 0.0108]
        - [0, 0.0112]
        segments: 40
    material:
      rgba: [0.15, 0.3, 0.8, 1]
      specular: 0.7
      shininess: 0.8
  collision:
  - type: cylinder
    size: [0.016, 0.005]
    pos: [0, 0, 0.006]
grasp: null
