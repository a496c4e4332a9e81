# The top drawer of a library drawer unit (two or three drawers stacked) pulled out past 60 % of its
# travel; the drawers below it stay shut.
family: open
targets: [top]
