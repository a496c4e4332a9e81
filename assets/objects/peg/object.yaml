# peg: a round wooden peg with chamfered ends; it fits peg_board's hole
category: peg
nouns:
- peg
- wooden peg
- dowel
- round peg
adjectives:
- wooden
- round
- red
base: free
mass: 0.03
friction: [1.0, 0.01, 0.001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.0]
      - [0.0105, 0.0]
      - [0.012, 0.0015]
      - [0.012, 0.078]
      - [0.0114, 0.0794]
      - [0.01, 0.08]
      - [0.0, 0.08]
      segments: 32
  material:
    rgba: [0.75, 0.22, 0.15, 1]
    specular: 0.35
    shininess: 0.4
    texture: wood
    seed: 31
    params:
      color: [0.75, 0.22, 0.15]
      dark: [0.55, 0.15, 0.1]
      planks: 1
      rings: 3.0
collision:
- type: cylinder
  size: [0.012, 0.04]
  pos: [0, 0, 0.04]
grasp:
  axis: [1, 0, 0]
  width: 0.024
  point: [0, 0, 0.05]
