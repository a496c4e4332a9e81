# Two coffee (or two tea) spills, one each side of a mug as the picture shows it; the one named by its
# side wiped with the sponge or a dish towel (80 % of its cells), the other left (at most 30 %), the mug standing.
family: wipe
naming: side
relations: [left_of, right_of]
tools: [sponge, "towel:blue", "towel:green"]
spills: [coffee, tea]
references: [mug_red, mug_white]
