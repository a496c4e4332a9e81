# cup_green: a tapered green plastic tumbler
category: cup
nouns:
- cup
- tumbler
- plastic cup
adjectives:
- green
- plastic
- tall
base: free
mass: 0.05
friction: [0.9, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.003]
      - [0.024, 0.003]
      - [0.025, 0.0]
      - [0.027, 0.001]
      - [0.036, 0.104]
      - [0.035, 0.105]
      - [0.034, 0.104]
      - [0.0255, 0.008]
      - [0.0, 0.008]
      segments: 48
  material:
    rgba: [0.3, 0.68, 0.4, 1]
    specular: 0.7
    shininess: 0.9
collision:
- type: mesh
  of: 0
grasp:
  axis: [0, 1, 0]
  width: 0.063
  point: [0, 0, 0.0525]
