# The square peg (27 mm across, tinted per seed) into the square hole of the shape sorter box (34 mm: 3.5 mm a
# side), turned to the hole over it; it falls inside. Decoys: round, triangular and square pegs of other colours.
family: insert
pegs: [peg_square]
receptacles: [shape_sorter_box, shape_sorter_box, "shape_sorter_box:red", "shape_sorter_box:blue"]
