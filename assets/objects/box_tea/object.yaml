# box_tea: a small printed cardboard box of tea bags, 6 x 8 x 5 cm, standing on its base
category: box
nouns:
- box
- tea box
- small box
- package
adjectives:
- printed
- cardboard
- green
base: free
mass: 0.08
friction: [0.6, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.06, 0.08, 0.05]
      radius: 0.0015
      segments: 2
  pos: [0, 0, 0.025]
  material:
    rgba: [0.3, 0.6, 0.35, 1]
    specular: 0.2
    shininess: 0.2
    texture: cardboard
    seed: 5
    params:
      color: [0.3, 0.6, 0.35]
      band: [0.95, 0.9, 0.75]
      ink: [0.2, 0.15, 0.1]
      label: TEA
collision:
- type: box
  size: [0.03, 0.04, 0.025]
  pos: [0, 0, 0.025]
grasp:
  axis: [1, 0, 0]
  width: 0.06
  point: [0, 0, 0.03]
