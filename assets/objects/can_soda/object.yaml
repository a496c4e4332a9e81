# can_soda: a soda can: printed body between metal bottom and top with its rim
category: can
nouns:
- can
- soda can
- drink can
- tin
adjectives:
- red
- metal
- aluminium
base: free
mass: 0.35
friction: [0.9, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.011]
      - [0.033, 0.011]
      - [0.033, 0.108]
      - [0.0, 0.108]
      segments: 48
  material:
    rgba: [0.78, 0.08, 0.1, 1]
    specular: 0.8
    shininess: 0.8
    texture: cardboard
    params:
      color: [0.78, 0.08, 0.1]
      band: [0.95, 0.95, 0.95]
      ink: [0.78, 0.08, 0.1]
      label: COLA
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.004]
      - [0.024, 0.004]
      - [0.026, 0.0]
      - [0.027, 0.0]
      - [0.033, 0.008]
      - [0.033, 0.012]
      - [0.0, 0.012]
      segments: 48
  material:
    rgba: [0.8, 0.8, 0.82, 1]
    specular: 0.9
    shininess: 0.9
    texture: brushed_metal
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.107]
      - [0.033, 0.107]
      - [0.033, 0.11]
      - [0.027, 0.118]
      - [0.027, 0.122]
      - [0.0255, 0.122]
      - [0.025, 0.119]
      - [0.0, 0.119]
      segments: 48
  material:
    rgba: [0.8, 0.8, 0.82, 1]
    specular: 0.9
    shininess: 0.9
    texture: brushed_metal
collision:
- type: cylinder
  size: [0.033, 0.061]
  pos: [0, 0, 0.061]
grasp:
  axis: [0, 1, 0]
  width: 0.066
  point: [0, 0, 0.06]
