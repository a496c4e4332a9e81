# bowl_blue: a blue glazed soup bowl, revolved profile with a foot ring and a rounded rim
category: bowl
nouns:
- bowl
- soup bowl
- ceramic bowl
adjectives:
- blue
- ceramic
- glazed
- round
base: free
mass: 0.32
friction: [0.9, 0.005, 0.0001]
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.003]
      - [0.032, 0.003]
      - [0.0335, 0.0]
      - [0.035, 0.0]
      - [0.036, 0.003]
      - [0.036, 0.006]
      - [0.0396, 0.0064]
      - [0.0431, 0.0074]
      - [0.0465, 0.0092]
      - [0.0499, 0.0116]
      - [0.0531, 0.0147]
      - [0.0561, 0.0184]
      - [0.0589, 0.0227]
      - [0.0615, 0.0276]
      - [0.0638, 0.0329]
      - [0.0658, 0.0387]
      - [0.0675, 0.0448]
      - [0.0689, 0.0513]
      - [0.07, 0.058]
      - [0.0699, 0.0593]
      - [0.0691, 0.0603]
      - [0.0679, 0.0609]
      - [0.0666, 0.0607]
      - [0.0656, 0.06]
      - [0.0651, 0.0588]
      - [0.064, 0.0522]
      - [0.0627, 0.046]
      - [0.061, 0.0402]
      - [0.0591, 0.0347]
      - [0.057, 0.0298]
      - [0.0546, 0.0253]
      - [0.052, 0.0214]
      - [0.0494, 0.0181]
      - [0.0466, 0.0154]
      - [0.0439, 0.0134]
      - [0.0412, 0.0121]
      - [0.0386, 0.0113]
      - [0.0355, 0.011]
      - [0.0, 0.011]
      segments: 64
  material:
    rgba: [0.16, 0.33, 0.68, 1]
    specular: 0.6
    shininess: 0.7
    texture: ceramic
    params:
      speckle: 0.2
collision:
- type: cylinder
  size: [0.04, 0.0055]
  pos: [0, 0, 0.0055]
- ring:
    radius: 0.0555
    height: 0.052
    count: 18
    thickness: 0.0035
    z: 0.006
    tilt: 33.2
grasp: null
container:
  floor: [0, 0, 0.011]
  half: [0.0288, 0.0288]
