# Any drawer of a library drawer unit (stacked, or two side by side), named by its place, starts pulled
# out 50-80 % of its travel and is pushed back in to within 1.5 cm; the others stay shut.
family: close
instruction: "Close the {part} of the {cabinet}"
layouts: [stack2, stack3, row2]
