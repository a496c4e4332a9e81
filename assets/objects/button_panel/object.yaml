# button_panel: a brushed-metal control panel with three domed push buttons (red, green, blue), each in a
# chrome bezel ring with a white legend plate in front of it (the panel's front: its -y side). The caps
# slide on sprung joints (300 N/m, 18 mm travel); collision: the housing as a box, each cap the convex
# hull of its domed mesh. scenes/press_button re-lays it for 2-4 buttons in drawn colours
# (sim2d3d/tasks/button_panel.py).
category: button panel
nouns: [panel, button panel, control panel, switch box]
adjectives: [grey, metal]
base: fixed
mass: 1.0
friction: [0.8, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.185, 0.08, 0.035]
      radius: 0.005
      segments: 3
  pos: [0.0, 0.0, 0.0175]
  material:
    rgba: [0.42, 0.43, 0.45, 1]
    specular: 0.5
    shininess: 0.5
    texture: brushed_metal
    params:
      color: [0.42, 0.43, 0.45]
- mesh:
    revolve:
      profile_rz:
      - [0.0141, 0.034]
      - [0.0185, 0.034]
      - [0.0185, 0.0362]
      - [0.0178, 0.0374]
      - [0.0152, 0.0378]
      - [0.0141, 0.0378]
      - [0.0141, 0.034]
      segments: 40
  pos: [-0.055, 0, 0]
  material:
    rgba: [0.78, 0.79, 0.81, 1]
    specular: 0.9
    shininess: 0.9
    reflectance: 0.15
- mesh:
    revolve:
      profile_rz:
      - [0.0141, 0.034]
      - [0.0185, 0.034]
      - [0.0185, 0.0362]
      - [0.0178, 0.0374]
      - [0.0152, 0.0378]
      - [0.0141, 0.0378]
      - [0.0141, 0.034]
      segments: 40
  pos: [0.0, 0, 0]
  material:
    rgba: [0.78, 0.79, 0.81, 1]
    specular: 0.9
    shininess: 0.9
    reflectance: 0.15
- mesh:
    revolve:
      profile_rz:
      - [0.0141, 0.034]
      - [0.0185, 0.034]
      - [0.0185, 0.0362]
      - [0.0178, 0.0374]
      - [0.0152, 0.0378]
      - [0.0141, 0.0378]
      - [0.0141, 0.034]
      segments: 40
  pos: [0.055, 0, 0]
  material:
    rgba: [0.78, 0.79, 0.81, 1]
    specular: 0.9
    shininess: 0.9
    reflectance: 0.15
- mesh:
    rounded_box:
      size: [0.026, 0.008, 0.001]
      radius: 0.0004
      segments: 1
  pos: [-0.055, -0.03, 0.035500000000000004]
  material:
    rgba: [0.93, 0.93, 0.9, 1]
    specular: 0.2
    shininess: 0.2
- mesh:
    rounded_box:
      size: [0.026, 0.008, 0.001]
      radius: 0.0004
      segments: 1
  pos: [0.0, -0.03, 0.035500000000000004]
  material:
    rgba: [0.93, 0.93, 0.9, 1]
    specular: 0.2
    shininess: 0.2
- mesh:
    rounded_box:
      size: [0.026, 0.008, 0.001]
      radius: 0.0004
      segments: 1
  pos: [0.055, -0.03, 0.035500000000000004]
  material:
    rgba: [0.93, 0.93, 0.9, 1]
    specular: 0.2
    shininess: 0.2
collision:
- type: box
  size: [0.0925, 0.04, 0.0175]
  pos: [0.0, 0.0, 0.0175]
parts:
- name: button_red
  category: button
  pos: [-0.055, 0, 0.035]
  joint:
    type: slide
    axis: [0, 0, 1]
    range: [-0.018, 0]
    stiffness: 300.0
    damping: 3.0
    armature: 0.001
  mass: 0.015
  visual:
  - mesh:
      revolve:
        profile_rz:
        - [0, -0.004]
        - [0.0135, -0.004]
        - [0.0135, 0.0117]
        - [0.0132, 0.0123]
        - [0.01263, 0.01296]
        - [0.01065, 0.01388]
        - [0.0086, 0.01464]
        - [0.00649, 0.01523]
        - [0.00435, 0.01566]
        - [0.00218, 0.01591]
        - [0.0, 0.016]
        segments: 40
    material:
      rgba: [0.82, 0.1, 0.08, 1]
      specular: 0.6
      shininess: 0.75
  collision:
  - {type: mesh, of: 0}
- name: button_green
  category: button
  pos: [0.0, 0, 0.035]
  joint:
    type: slide
    axis: [0, 0, 1]
    range: [-0.018, 0]
    stiffness: 300.0
    damping: 3.0
    armature: 0.001
  mass: 0.015
  visual:
  - mesh:
      revolve:
        profile_rz:
        - [0, -0.004]
        - [0.0135, -0.004]
        - [0.0135, 0.0117]
        - [0.0132, 0.0123]
        - [0.01263, 0.01296]
        - [0.01065, 0.01388]
        - [0.0086, 0.01464]
        - [0.00649, 0.01523]
        - [0.00435, 0.01566]
        - [0.00218, 0.01591]
        - [0.0, 0.016]
        segments: 40
    material:
      rgba: [0.1, 0.62, 0.2, 1]
      specular: 0.6
      shininess: 0.75
  collision:
  - {type: mesh, of: 0}
- name: button_blue
  category: button
  pos: [0.055, 0, 0.035]
  joint:
    type: slide
    axis: [0, 0, 1]
    range: [-0.018, 0]
    stiffness: 300.0
    damping: 3.0
    armature: 0.001
  mass: 0.015
  visual:
  - mesh:
      revolve:
        profile_rz:
        - [0, -0.004]
        - [0.0135, -0.004]
        - [0.0135, 0.0117]
        - [0.0132, 0.0123]
        - [0.01263, 0.01296]
        - [0.01065, 0.01388]
        - [0.0086, 0.01464]
        - [0.00649, 0.01523]
        - [0.00435, 0.01566]
        - [0.00218, 0.01591]
        - [0.0, 0.016]
        segments: 40
    material:
      rgba: [0.12, 0.3, 0.82, 1]
      specular: 0.6
      shininess: 0.75
  collision:
  - {type: mesh, of: 0}
grasp: null
