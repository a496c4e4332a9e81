# box_crackers: a printed cardboard cracker box
category: box
nouns:
- box
- cracker box
- cereal box
- package
adjectives:
- printed
- cardboard
- orange
base: free
mass: 0.3
friction: [0.8, 0.005, 0.0001]
visual:
- mesh:
    rounded_box:
      size: [0.16, 0.06, 0.21]
      radius: 0.002
      segments: 2
  pos: [0, 0, 0.105]
  material:
    rgba: [0.9, 0.55, 0.15, 1]
    specular: 0.2
    shininess: 0.2
    texture: cardboard
    params:
      color: [0.92, 0.58, 0.16]
      band: [0.75, 0.1, 0.1]
      label: CRACKERS
collision:
- type: box
  size: [0.08, 0.03, 0.105]
  pos: [0, 0, 0.105]
grasp:
  axis: [0, 1, 0]
  width: 0.06
  point: [0, 0, 0.12]
