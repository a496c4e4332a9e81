# The same lid, open 0.6-0.9 of its travel, slid back to within 15 mm of shut.
family: slide
instruction: "Close the sliding {part} of the {object}"
to: shut
