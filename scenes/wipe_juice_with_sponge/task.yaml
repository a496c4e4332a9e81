# A juice spill (orange or grape) and a coffee or tea one either side of a bowl; the juice wiped with the
# sponge (80 % of its cells), the other spill left (at most 30 %), the bowl standing.
family: wipe
naming: kind
instruction: "Wipe up the {spill} with the {tool}"
tools: [sponge]
spills: [orange juice, grape juice]
references: [bowl_white, bowl_wood, plate_white]
