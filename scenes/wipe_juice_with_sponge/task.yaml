# A juice spill (orange or grape) and a coffee or tea one either side of a bowl; the juice wiped with the
# sponge (80 % of its cells), the other spill left (at most 30 %), the bowl standing.
family: wipe
naming: kind
instruction: "Wipe up the {spill} with the {tool}"
tools: [sponge]
spills: [orange juice, grape juice]
references: [bowl_white, bowl_wood, plate_white]
# the sponge held at a fixed press rides up in the pads: 2 mm below the grasp height wipes more than 4
# (oracle, dev seeds 5000:5060: 1 mm 58/60, 2 mm 58/60, 3 mm 57/60, 4 mm 55/60, 6 mm 36/60)
press_depth_m: 0.002
