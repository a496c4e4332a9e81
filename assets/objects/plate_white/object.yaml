# plate_white: a white dinner plate with a raised rim and a blue band on it
category: plate
nouns:
- plate
- dinner plate
- dish
adjectives:
- white
- ceramic
- round
- flat
base: free
mass: 0.45
friction: [0.9, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.002]
      - [0.0562, 0.002]
      - [0.0572, 0.0]
      - [0.0602, 0.0]
      - [0.0642, 0.003]
      - [0.0742, 0.006]
      - [0.1, 0.016]
      - [0.108, 0.021]
      - [0.11, 0.0215]
      - [0.1095, 0.022]
      - [0.107, 0.022]
      - [0.099, 0.019]
      - [0.0722, 0.01]
      - [0.0642, 0.007]
      - [0.0, 0.007]
      segments: 72
  material:
    rgba: [0.95, 0.95, 0.93, 1]
    specular: 0.6
    shininess: 0.8
    texture: ceramic
- mesh:
    revolve:
      profile_rz:
      - [0.1013, 0.0201]
      - [0.1049, 0.0214]
      - [0.1048, 0.0219]
      - [0.1012, 0.0206]
      - [0.1013, 0.0201]
      segments: 72
  material:
    rgba: [0.15, 0.3, 0.6, 1]
    specular: 0.6
    shininess: 0.8
collision:
- type: cylinder
  size: [0.0682, 0.0035]
  pos: [0, 0, 0.0035]
- ring:
    radius: 0.0891
    height: 0.019
    count: 20
    thickness: 0.003
    z: 0.003
    tilt: 69.1
grasp: null
container:
  floor: [0, 0, 0.007]
  half: [0.0477, 0.0477]
