# apple: a red apple: revolved, broader at the shoulders, dimpled at stem and base, with a stem
category: apple
nouns:
- apple
- fruit
adjectives:
- red
- fresh
- round
- shiny
base: free
mass: 0.15
friction: [1.0, 0.01, 0.0005]
condim: 6
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.006]
      - [0.011, 0.0]
      - [0.0017, 0.0]
      - [0.0063, 0.0006]
      - [0.0107, 0.0017]
      - [0.0149, 0.0034]
      - [0.0188, 0.0057]
      - [0.0223, 0.0085]
      - [0.0255, 0.0117]
      - [0.0282, 0.0154]
      - [0.0305, 0.0194]
      - [0.0324, 0.0236]
      - [0.0338, 0.0281]
      - [0.0347, 0.0327]
      - [0.0352, 0.0373]
      - [0.0351, 0.0419]
      - [0.0345, 0.0464]
      - [0.0334, 0.0506]
      - [0.0316, 0.0546]
      - [0.0291, 0.0583]
      - [0.026, 0.0615]
      - [0.0222, 0.0643]
      - [0.0178, 0.0666]
      - [0.0129, 0.0683]
      - [0.0076, 0.0694]
      - [0.0021, 0.07]
      - [0.0099, 0.069]
      - [0.0, 0.059]
      segments: 48
  material:
    rgba: [0.72, 0.1, 0.08, 1]
    specular: 0.6
    shininess: 0.6
    texture: ceramic
    params:
      speckle: 0.25
- mesh:
    loft:
      spine:
      - [0, 0, 0.058]
      - [0.0005, 0, 0.066]
      - [0.0025, 0, 0.075]
      - [0.005, 0, 0.079]
      radii: [0.0018, 0.0016, 0.0014, 0.0012]
      sides: 6
  material:
    rgba: [0.35, 0.22, 0.1, 1]
    specular: 0.1
    shininess: 0.1
collision:
- type: mesh
  of: 0
grasp:
  axis: [0, 1, 0]
  width: 0.074
  point: [0, 0, 0.036]
