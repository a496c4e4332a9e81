# The bottom drawer of a library drawer unit (two or three stacked), the lowest handle, pulled out past
# 60 % of its travel; the drawers above it stay shut.
family: open
instruction: "Pull out the {part} of the {cabinet}"
targets: [bottom]
