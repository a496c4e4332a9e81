# mug_red: a red coffee mug with a lofted handle
category: mug
nouns:
- mug
- coffee mug
- cup
adjectives:
- red
- ceramic
- glazed
base: free
mass: 0.3
friction: [1.0, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.002]
      - [0.033, 0.002]
      - [0.034, 0.0]
      - [0.036, 0.0]
      - [0.037, 0.003]
      - [0.037, 0.093]
      - [0.0362, 0.0948]
      - [0.0347, 0.095]
      - [0.0333, 0.0948]
      - [0.0325, 0.093]
      - [0.0325, 0.012]
      - [0.0295, 0.009]
      - [0.0, 0.009]
      segments: 56
  material:
    rgba: [0.72, 0.12, 0.1, 1]
    specular: 0.6
    shininess: 0.7
    texture: ceramic
- mesh:
    loft:
      spine:
      - [0.0385, 0.0, 0.0223]
      - [0.043, 0.0, 0.0245]
      - [0.0471, 0.0, 0.0278]
      - [0.0504, 0.0, 0.0322]
      - [0.053, 0.0, 0.0375]
      - [0.0545, 0.0, 0.0433]
      - [0.0551, 0.0, 0.0494]
      - [0.0545, 0.0, 0.0555]
      - [0.053, 0.0, 0.0613]
      - [0.0504, 0.0, 0.0666]
      - [0.0471, 0.0, 0.071]
      - [0.043, 0.0, 0.0743]
      - [0.0385, 0.0, 0.0765]
      radii: [0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055, 0.0055]
      sides: 12
      aspect: 0.7
  material:
    rgba: [0.72, 0.12, 0.1, 1]
    specular: 0.6
    shininess: 0.7
    texture: ceramic
collision:
- type: cylinder
  size: [0.037, 0.0475]
  pos: [0, 0, 0.0475]
- type: box
  size: [0.011, 0.005, 0.0252]
  pos: [0.049, 0, 0.0494]
grasp:
  axis: [0, 1, 0]
  width: 0.074
  point: [0, 0, 0.0475]
