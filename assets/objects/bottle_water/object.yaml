# bottle_water: a plastic water bottle: revolved body with grip rings, shoulder, neck and a blue cap
category: bottle
nouns:
- bottle
- water bottle
- plastic bottle
adjectives:
- blue
- plastic
- clear
- tall
base: free
mass: 0.3
friction: [0.9, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.003]
      - [0.027, 0.003]
      - [0.029, 0.0]
      - [0.031, 0.001]
      - [0.032, 0.004]
      - [0.032, 0.05]
      - [0.03, 0.055]
      - [0.032, 0.06]
      - [0.032, 0.12]
      - [0.03, 0.14]
      - [0.025, 0.16]
      - [0.017, 0.172]
      - [0.0135, 0.178]
      - [0.0135, 0.186]
      - [0.0145, 0.187]
      - [0.0145, 0.189]
      - [0.0125, 0.19]
      - [0.0, 0.19]
      segments: 48
  material:
    rgba: [0.62, 0.8, 0.92, 0.8]
    specular: 0.9
    shininess: 0.95
    reflectance: 0.1
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.188]
      - [0.0148, 0.188]
      - [0.0152, 0.19]
      - [0.0152, 0.206]
      - [0.0145, 0.207]
      - [0.0, 0.207]
      segments: 32
  material:
    rgba: [0.1, 0.3, 0.75, 1]
    specular: 0.4
    shininess: 0.5
collision:
- type: mesh
  of: 0
- type: mesh
  of: 1
grasp:
  axis: [0, 1, 0]
  width: 0.064
  point: [0, 0, 0.11]
