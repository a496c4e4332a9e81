# The natural wooden cube (4.5 cm) stacked on the red cube (4 cm): its centre on the smaller top.
family: stack
items: [block_natural]
references: [block_red]
