# peg: a round wooden peg of a shape sorter, 38 mm across, 70 mm tall, chamfered ends; it fits
# peg_board's round hole (and no other)
category: peg
nouns:
- peg
- round peg
- wooden peg
- dowel
adjectives:
- red
- wooden
- round
base: free
mass: 0.05
friction: [1.0, 0.01, 0.001]
condim: 4
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.0]
      - [0.0175, 0.0]
      - [0.019, 0.0015]
      - [0.019, 0.0685]
      - [0.0175, 0.07]
      - [0.0, 0.07]
      segments: 40
  material:
    rgba: [0.8, 0.16, 0.12, 1]
    specular: 0.35
    shininess: 0.4
    texture: wood
    seed: 31
    params:
      color: [0.8, 0.16, 0.12]
      dark: [0.62, 0.12, 0.09]
      planks: 1
      rings: 6.0
collision:
- type: cylinder
  size: [0.019, 0.035]
  pos: [0, 0, 0.035]
grasp:
  axis: [1, 0, 0]
  width: 0.038
  point: [0, 0, 0.056]
