# lemon: a lemon lying on its side: revolved with pointed ends
category: lemon
nouns:
- lemon
- fruit
- citrus
adjectives:
- yellow
- fresh
- oval
base: free
mass: 0.1
friction: [1.0, 0.01, 0.0005]
condim: 6
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.0]
      - [0.0035, 0.0015]
      - [0.0025, 0.0063]
      - [0.006, 0.0072]
      - [0.0097, 0.0088]
      - [0.0134, 0.011]
      - [0.0168, 0.0138]
      - [0.02, 0.0172]
      - [0.0229, 0.021]
      - [0.0252, 0.0253]
      - [0.027, 0.0298]
      - [0.0283, 0.0346]
      - [0.0289, 0.0395]
      - [0.0289, 0.0445]
      - [0.0283, 0.0494]
      - [0.027, 0.0542]
      - [0.0252, 0.0587]
      - [0.0229, 0.063]
      - [0.02, 0.0668]
      - [0.0168, 0.0702]
      - [0.0134, 0.073]
      - [0.0097, 0.0752]
      - [0.006, 0.0768]
      - [0.0025, 0.0777]
      - [0.0035, 0.0825]
      - [0.0, 0.084]
      segments: 36
  pos: [-0.042, 0, 0.029]
  euler: [0, 90, 0]
  material:
    rgba: [0.97, 0.86, 0.2, 1]
    specular: 0.5
    shininess: 0.4
    texture: plaster
    params:
      color: [0.97, 0.86, 0.22]
      roughness: 2.0
collision:
- type: ellipsoid
  size: [0.038, 0.029, 0.029]
  pos: [0, 0, 0.029]
grasp:
  axis: [0, 1, 0]
  width: 0.058
  point: [0, 0, 0.029]
