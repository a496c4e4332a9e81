# sponge: a kitchen sponge: soft yellow block under a green scouring pad
category: sponge
nouns:
- sponge
- kitchen sponge
- scrubber
adjectives:
- yellow
- green
- soft
base: free
mass: 0.03
friction: [1.2, 0.01, 0.0002]
visual:
- mesh:
    rounded_box:
      size: [0.095, 0.064, 0.024]
      radius: 0.006
      segments: 3
  pos: [0, 0, 0.012]
  material:
    rgba: [0.95, 0.8, 0.2, 1]
    specular: 0.05
    shininess: 0.1
    texture: fabric
    params:
      color: [0.95, 0.8, 0.22]
      weft: [0.88, 0.72, 0.16]
      threads: 96
- mesh:
    rounded_box:
      size: [0.095, 0.064, 0.008]
      radius: 0.0015
      segments: 2
  pos: [0, 0, 0.0275]
  material:
    rgba: [0.15, 0.45, 0.2, 1]
    specular: 0.05
    shininess: 0.1
    texture: fabric
    params:
      color: [0.15, 0.45, 0.2]
      weft: [0.1, 0.32, 0.14]
      threads: 64
collision:
- type: box
  size: [0.0475, 0.032, 0.0157]
  pos: [0, 0, 0.0157]
grasp:
  axis: [0, 1, 0]
  width: 0.064
  point: [0, 0, 0.016]
