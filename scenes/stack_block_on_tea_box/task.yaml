# A toy cube (red or natural wood) stacked on the tea box's lid.
family: stack
items: [block_red, block_natural]
references: [box_tea]
