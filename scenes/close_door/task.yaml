# The library cupboard's door starts open 30-45 degrees (its handle still in view) and is pushed shut to within 6 degrees.
family: close
instruction: "Shut the {part} of the {cabinet}"
part: door
