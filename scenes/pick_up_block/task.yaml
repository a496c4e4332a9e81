# A toy block (red cube, natural cube or blue brick) lifted 12 cm off the table and held there.
family: pick_up
items: [block_red, block_natural, block_blue]
lift_height_m: 0.12
