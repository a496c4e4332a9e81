# orange: an orange with a dimpled peel and its green calyx
category: orange
nouns:
- orange
- fruit
adjectives:
- orange
- fresh
- round
base: free
mass: 0.14
friction: [1.0, 0.01, 0.0005]
condim: 6
visual:
- mesh:
    revolve:
      profile_rz:
      - [0.0, 0.002]
      - [0.012, 0.0]
      - [0.0018, 0.0]
      - [0.0075, 0.0007]
      - [0.013, 0.0022]
      - [0.0182, 0.0045]
      - [0.0229, 0.0076]
      - [0.0271, 0.0112]
      - [0.0305, 0.0155]
      - [0.0332, 0.0201]
      - [0.035, 0.0252]
      - [0.0359, 0.0304]
      - [0.0359, 0.0356]
      - [0.035, 0.0408]
      - [0.0332, 0.0459]
      - [0.0305, 0.0505]
      - [0.0271, 0.0548]
      - [0.0229, 0.0584]
      - [0.0182, 0.0615]
      - [0.013, 0.0638]
      - [0.0075, 0.0653]
      - [0.0018, 0.066]
      - [0.0108, 0.065]
      - [0.0, 0.064]
      segments: 40
  material:
    rgba: [0.96, 0.55, 0.08, 1]
    specular: 0.4
    shininess: 0.3
    texture: plaster
    params:
      color: [0.96, 0.55, 0.08]
      roughness: 2.0
- mesh:
    revolve:
      profile_rz:
      - [0, 0.0635]
      - [0.004, 0.0635]
      - [0.0035, 0.0655]
      - [0, 0.0662]
      segments: 10
  material:
    rgba: [0.3, 0.45, 0.15, 1]
    specular: 0.1
    shininess: 0.1
collision:
- type: mesh
  of: 0
grasp:
  axis: [0, 1, 0]
  width: 0.072
  point: [0, 0, 0.033]
