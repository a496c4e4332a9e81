# towel: a dish towel folded over: a thin box collider under a two-layer cloth mesh with a rounded fold
category: towel
nouns:
- towel
- dish towel
- tea towel
- cloth
adjectives:
- red
- checked
- cotton
- folded
- soft
base: free
mass: 0.08
friction: [1.2, 0.01, 0.0002]
visual:
- mesh:
    extrude:
      polygon_xy:
      - [-0.0945, 0.0]
      - [0.098, 0.0]
      - [0.1, 0.0015]
      - [0.099, 0.0055]
      - [0.074, 0.0058]
      - [0.07, 0.0112]
      - [0.0573, 0.0104]
      - [0.0447, 0.0103]
      - [0.032, 0.0111]
      - [0.0194, 0.0118]
      - [0.0067, 0.0115]
      - [-0.0059, 0.0106]
      - [-0.0186, 0.0102]
      - [-0.0312, 0.0108]
      - [-0.0439, 0.0117]
      - [-0.0565, 0.0117]
      - [-0.0692, 0.0108]
      - [-0.0818, 0.0102]
      - [-0.0945, 0.0106]
      - [-0.0966, 0.0106]
      - [-0.0984, 0.0094]
      - [-0.0996, 0.0076]
      - [-0.1, 0.0055]
      - [-0.0996, 0.0034]
      - [-0.0984, 0.0016]
      - [-0.0966, 0.0004]
      height: 0.13
  pos: [0, 0.065, 0]
  euler: [90, 0, 0]
  material:
    rgba: [0.75, 0.2, 0.18, 1]
    specular: 0.02
    shininess: 0.05
    texture: fabric
    texrepeat: [3, 2]
    params:
      color: [0.75, 0.2, 0.18]
      weft: [0.9, 0.86, 0.78]
      threads: 32
collision:
- type: box
  size: [0.1, 0.065, 0.0055]
  pos: [0, 0, 0.0055]
grasp: null
