# The red toy cube stacked on the blue toy brick (its centre on the brick's top, the brick standing).
family: stack
items: [block_red]
references: [block_blue]
