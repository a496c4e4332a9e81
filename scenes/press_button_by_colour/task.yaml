# One of the library panel's three buttons (red, green, blue) named by its colour; the other two must stay up.
family: press
naming: colour
