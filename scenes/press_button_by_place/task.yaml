# One of the library panel's three buttons named by its place in the picture (left, middle, right), not
# by its colour; the other two must stay up.
family: press
naming: place
