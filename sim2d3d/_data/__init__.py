"""In an installed wheel, this package holds the shipped data folders `assets/` and `scenes/`.

They sit side by side (as at the top of the repository), so a scene's relative include such as
`../../assets/tabletop/tabletop.xml` resolves in both layouts; see sim2d3d/paths.py.
"""
