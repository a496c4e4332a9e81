# apple: a red apple: revolved with dimples at stem and base, and a stem
category: apple
nouns:
- apple
- fruit
adjectives:
- red
- fresh
- round
- shiny
base: free
mass: 0.15
friction: [1.0, 0.01, 0.0005]
condim: 6
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.004]
      - [0.01, 0.0]
      - [0.002, 0.0]
      - [0.0084, 0.0007]
      - [0.0144, 0.0023]
      - [0.0198, 0.0047]
      - [0.0246, 0.0078]
      - [0.0285, 0.0116]
      - [0.0315, 0.0159]
      - [0.0338, 0.0208]
      - [0.0352, 0.0259]
      - [0.0359, 0.0313]
      - [0.0359, 0.0367]
      - [0.0352, 0.0421]
      - [0.0338, 0.0472]
      - [0.0315, 0.0521]
      - [0.0285, 0.0564]
      - [0.0246, 0.0602]
      - [0.0198, 0.0633]
      - [0.0144, 0.0657]
      - [0.0084, 0.0673]
      - [0.002, 0.068]
      - [0.009, 0.067]
      - [0.0, 0.06]
      segments: 40
  material:
    rgba: [0.72, 0.1, 0.08, 1]
    specular: 0.7
    shininess: 0.7
- mesh:
    loft:
      spine:
      - [0, 0, 0.058]
      - [0.001, 0, 0.068]
      - [0.003, 0, 0.076]
      radii: [0.0018, 0.0015, 0.0013]
      sides: 6
  material:
    rgba: [0.35, 0.22, 0.1, 1]
    specular: 0.1
    shininess: 0.1
collision:
- type: mesh
  of: 0
grasp:
  axis: [0, 1, 0]
  width: 0.072
  point: [0, 0, 0.036]
