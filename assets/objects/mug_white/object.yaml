# mug_white: a white tea mug
category: mug
nouns:
- mug
- coffee mug
- tea mug
- cup
adjectives:
- white
- ceramic
base: free
mass: 0.3
friction: [1.0, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.002]
      - [0.032, 0.002]
      - [0.033, 0.0]
      - [0.035, 0.0]
      - [0.036, 0.003]
      - [0.036, 0.088]
      - [0.0352, 0.0898]
      - [0.0337, 0.09]
      - [0.0323, 0.0898]
      - [0.0315, 0.088]
      - [0.0315, 0.012]
      - [0.0285, 0.009]
      - [0.0, 0.009]
      segments: 56
  material:
    rgba: [0.94, 0.93, 0.9, 1]
    specular: 0.6
    shininess: 0.7
    texture: ceramic
    texrepeat: [4, 2]
    params:
      speckle: 0.1
- mesh:
    loft:
      spine:
      - [0.0375, 0.0, 0.0197]
      - [0.042, 0.0, 0.0219]
      - [0.0461, 0.0, 0.0252]
      - [0.0494, 0.0, 0.0296]
      - [0.052, 0.0, 0.0349]
      - [0.0535, 0.0, 0.0407]
      - [0.0541, 0.0, 0.0468]
      - [0.0535, 0.0, 0.0529]
      - [0.052, 0.0, 0.0587]
      - [0.0494, 0.0, 0.064]
      - [0.0461, 0.0, 0.0684]
      - [0.042, 0.0, 0.0717]
      - [0.0375, 0.0, 0.0739]
      radii: [0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055]
      sides: 12
      aspect: 0.7
  material:
    rgba: [0.94, 0.93, 0.9, 1]
    specular: 0.6
    shininess: 0.7
    texture: ceramic
    texrepeat: [4, 2]
    params:
      speckle: 0.1
collision:
- type: cylinder
  size: [0.036, 0.045]
  pos: [0, 0, 0.045]
- type: box
  size: [0.011, 0.005, 0.0252]
  pos: [0.048, 0, 0.0468]
grasp:
  axis: [0, 1, 0]
  width: 0.072
  point: [0, 0, 0.045]
