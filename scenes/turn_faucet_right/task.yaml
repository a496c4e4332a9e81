# The same tap's lever pushed over the other way: its knob 45 deg or more towards the picture's right.
family: turn
instruction: "Push the {part} of the {object} over to the {side}"
side: right
