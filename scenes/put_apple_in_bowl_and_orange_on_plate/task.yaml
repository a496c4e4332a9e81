# Two pick-and-place steps: an apple put into a bowl, then an orange on a plate, each item beside its
# own reference on one side of the table (the bowl nearer the robot than the apple: farther from the
# camera, where it hides no apple behind it), the two steps on opposite sides (the layout draws them
# again until their footprints clear). The second step's bodies are item2 / reference2.
# The apple at most 0.605 m from the robot's base (as the one-step put_apple_on_plate's 0.61 m): at x 0.6,
# |y| 0.3 (0.67 m) the carry tracked badly and dropped it beside the bowl (docs/tasks.md, issue 25).
family: sequence
instruction: "{step1} and {step2}"
steps:
  - family: pick_place
    instruction: "Put the {item} {relation} the {reference}"
    relations: [in]
    items: [apple, apple_green]
    references: [bowl_white, bowl_wood]
    item_x: [0.46, 0.55]
    item_abs_y: [0.2, 0.26]
    reference_x: [0.34, 0.44]
    reference_y: [-0.28, -0.2]
  - family: pick_place
    instruction: "put the {item} {relation} the {reference}"
    relations: [on]
    items: [orange]
    references: [plate_white, plate_green]
    item_x: [0.34, 0.44]
    item_abs_y: [0.2, 0.3]
    reference_x: [0.5, 0.6]
    reference_y: [-0.3, -0.22]
