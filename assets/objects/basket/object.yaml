# basket: a round woven basket with a rolled rim
category: basket
nouns:
- basket
- wicker basket
- bread basket
adjectives:
- woven
- wicker
- brown
- round
base: free
mass: 0.35
friction: [1.0, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.002]
      - [0.078, 0.002]
      - [0.08, 0.0]
      - [0.082, 0.002]
      - [0.0841, 0.01]
      - [0.0871, 0.0242]
      - [0.0901, 0.0384]
      - [0.0931, 0.0526]
      - [0.0961, 0.0668]
      - [0.0992, 0.081]
      - [0.103, 0.082]
      - [0.104, 0.085]
      - [0.102, 0.089]
      - [0.096, 0.09]
      - [0.091, 0.087]
      - [0.091, 0.081]
      - [0.0903, 0.077]
      - [0.087, 0.0613]
      - [0.0836, 0.0455]
      - [0.0803, 0.0297]
      - [0.077, 0.014]
      - [0.0, 0.01]
      segments: 56
  material:
    rgba: [0.68, 0.5, 0.28, 1]
    specular: 0.1
    shininess: 0.2
    texture: fabric
    texrepeat: [6, 2]
    params:
      color: [0.66, 0.48, 0.26]
      weft: [0.52, 0.36, 0.18]
      threads: 24
collision:
- type: cylinder
  size: [0.082, 0.005]
  pos: [0, 0, 0.005]
- ring:
    radius: 0.087
    height: 0.085
    count: 20
    thickness: 0.004
    z: 0.0
    tilt: 12.0
grasp: null
container:
  floor: [0, 0, 0.01]
  half: [0.05, 0.05]
