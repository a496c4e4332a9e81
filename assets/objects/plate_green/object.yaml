# plate_green: a small green side plate
category: plate
nouns:
- plate
- side plate
- small plate
- dish
adjectives:
- green
- ceramic
- small
- round
base: free
mass: 0.25
friction: [0.9, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.002]
      - [0.0407, 0.002]
      - [0.0417, 0.0]
      - [0.0447, 0.0]
      - [0.0487, 0.003]
      - [0.0587, 0.006]
      - [0.075, 0.012]
      - [0.083, 0.017]
      - [0.085, 0.0175]
      - [0.0845, 0.018]
      - [0.082, 0.018]
      - [0.074, 0.015]
      - [0.0567, 0.01]
      - [0.0487, 0.007]
      - [0.0, 0.007]
      segments: 72
  material:
    rgba: [0.45, 0.62, 0.42, 1]
    specular: 0.6
    shininess: 0.8
    texture: ceramic
- mesh:
    revolve:
      profile_rz:
      - [0.0763, 0.0161]
      - [0.0799, 0.0174]
      - [0.0798, 0.0179]
      - [0.0762, 0.0166]
      - [0.0763, 0.0161]
      segments: 72
  material:
    rgba: [0.95, 0.95, 0.9, 1]
    specular: 0.6
    shininess: 0.8
collision:
- type: cylinder
  size: [0.0527, 0.0035]
  pos: [0, 0, 0.0035]
- ring:
    radius: 0.0689
    height: 0.015
    count: 20
    thickness: 0.003
    z: 0.003
    tilt: 69.6
grasp: null
container:
  floor: [0, 0, 0.007]
  half: [0.0369, 0.0369]
