# A wooden toy block into the wicker basket: released over the rim, resting on its floor.
family: pick_place
relations: [in]
items: [block_red, block_natural, block_blue]
references: [basket]
