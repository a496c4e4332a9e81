# banana: a banana lying on its side: a six-sided section lofted along an arc, with stem and tip
category: banana
nouns:
- banana
- fruit
adjectives:
- yellow
- ripe
- curved
base: free
mass: 0.12
friction: [1.0, 0.01, 0.0005]
condim: 6
visual:
- mesh:
    loft:
      spine:
      - [-0.0903, 0.0079, 0.0058]
      - [-0.0787, 0.0007, 0.0123]
      - [-0.0665, -0.0055, 0.0144]
      - [-0.0538, -0.0107, 0.0161]
      - [-0.0407, -0.0147, 0.0173]
      - [-0.0273, -0.0177, 0.0182]
      - [-0.0137, -0.0194, 0.0187]
      - [0.0, -0.02, 0.0188]
      - [0.0137, -0.0194, 0.0187]
      - [0.0273, -0.0177, 0.0182]
      - [0.0407, -0.0147, 0.0173]
      - [0.0538, -0.0107, 0.0161]
      - [0.0665, -0.0055, 0.0144]
      - [0.0787, 0.0007, 0.0123]
      - [0.0903, 0.0079, 0.0053]
      radii: [0.0045, 0.0109, 0.0131, 0.0147, 0.0159, 0.0168, 0.0173, 0.0175, 0.0173, 0.0168, 0.0159, 0.0147, 0.0131,
        0.0109, 0.004]
      sides: 6
      aspect: 1.08
  material:
    rgba: [0.96, 0.82, 0.25, 1]
    specular: 0.35
    shininess: 0.4
- mesh:
    loft:
      spine:
      - [-0.0915, 0.0087, 0.0058]
      - [-0.0996, 0.0137, 0.0068]
      - [-0.1057, 0.0175, 0.0098]
      radii: [0.0042, 0.0035, 0.0038]
      sides: 6
  material:
    rgba: [0.45, 0.5, 0.2, 1]
    specular: 0.2
    shininess: 0.2
- mesh:
    loft:
      spine:
      - [0.0888, 0.007, 0.0053]
      - [0.0934, 0.0098, 0.0053]
      radii: [0.0036, 0.0]
      sides: 6
  material:
    rgba: [0.2, 0.15, 0.08, 1]
    specular: 0.1
    shininess: 0.1
collision:
- type: capsule
  size: [0.012, 0.034]
  pos: [-0.0588, -0.0049, 0.012]
  euler: [0, 90, -22.1]
- type: capsule
  size: [0.0161, 0.034]
  pos: [0.0067, -0.0162, 0.0161]
  euler: [0, 90, 2.46]
- type: capsule
  size: [0.0111, 0.0273]
  pos: [0.0655, -0.0034, 0.0111]
  euler: [0, 90, 24.56]
grasp:
  axis: [0, 1, 0]
  width: 0.033
  point: [0, -0.015, 0.018]
