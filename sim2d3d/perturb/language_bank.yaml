# perturb.language's written paraphrase bank (read and checked by sim2d3d/perturb/language_bank.py).
#
# Every list is split into `in` (what perturb.split=in, the default, draws) and `out` (the held-out
# part: perturb.split=out draws only from it). No entry is in both parts of one list.
#
# scenes.<scene>: the scene's default instruction `template` (a scene whose config holds another
# template is not paraphrased: a one-line error says so), its `things` (what the instruction names),
# `verbs` (placeholder -> a verb group of `verbs`), `position` (the things a referring expression by
# position may name, in order of preference) and its templates: `plain` keeps the scene's word order
# (the first `plain.in` entry is the scene's own sentence), `reordered` changes it (levels >= 2).
# In a template, {thing} is the thing's noun phrase without its article, {verb} / {Verb} a verb of
# the group (capitalised), nothing else.
#
# A thing: `phrase` (its words in the scene's template, e.g. "{color} block"), `library` (where its
# library object is: "state.<field>[.<key>]", "config.<field>", or an object name; "" when it is not
# a library object), `category` (its scene-object category when `library` is ""), `name` (its scene
# object's name; default: the one scene object of its role and category), `role`, `on_table` (it
# stands on the table: "on the table" is true of it), and `words` (nouns for a thing that is not a
# library object, split in/out; a library object's nouns come from the library, `heldout_nouns`).

heldout_nouns:  # library nouns only perturb.split=out uses (every other library noun is in-domain)
  - cube
  - brick
  - soup bowl
  - cereal bowl
  - salad bowl
  - placemat
  - drink coaster
  - package
  - dowel
  - shape sorter
  - dresser
  - switch box
  - cloth
  - tumbler
  - scrubber
  - citrus
  - dish

extra_adjectives:  # library adjectives verbosity may add (true of an object whatever its tint)
  before: [round, square, rectangular, triangular, arched, long, tall, flat, deep, curved, oval, folded, soft]  # no sizes: they are relative
  material: [wooden, ceramic, plastic, metal, cardboard, cotton, felt, woven, glazed]  # next to the noun

position_words: [left, right, top, middle, bottom, leftmost, rightmost, front, back]  # a thing already placed by the scene's words

politeness:
  in: ["Please {s}", "{s}, please", "Could you {s}?", "Can you {s}?", "Would you please {s}?", "I'd like you to {s}"]
  out: ["Kindly {s}", "Go ahead and {s}", "If you would, {s}", "Be so kind as to {s}", "I need you to {s}"]

clauses:
  lead:
    in: ["When you are ready, ", "For this task, ", "Without rushing, ", "Now, "]
    out: ["Whenever you like, ", "As your next move, ", "In one go, "]
  trail:
    in: [" carefully", " without knocking anything over", " gently", " with care"]
    out: [" steadily", " without disturbing the other objects", " with a steady hand"]

on_table:
  in: ["{thing} that is on the table", "{thing} that stands on the table"]
  out: ["{thing} resting on the tabletop"]

positions:  # a referring expression by position; {noun} is the thing's words without its colour
  left:
    in: ["{noun} on the left", "leftmost {noun}"]
    out: ["{noun} furthest to the left", "left-hand {noun}"]
  right:
    in: ["{noun} on the right", "rightmost {noun}"]
    out: ["{noun} furthest to the right", "right-hand {noun}"]
  near:
    in: ["{noun} nearest the robot", "{noun} closest to the robot"]
    out: ["{noun} nearest to the arm"]
  far:
    in: ["{noun} farthest from the robot", "{noun} furthest from the robot"]
    out: ["{noun} farthest from the arm"]

verbs:
  put: {in: [put, place, set], out: [drop, deposit]}
  move: {in: [move, put, place], out: [set, bring]}
  push: {in: [push, slide, shove], out: [nudge]}
  lift: {in: [pick up, lift, grab], out: [raise, hoist]}
  turn: {in: [turn, swing, rotate], out: [twist, swivel]}
  slide: {in: [slide, move, push], out: [glide, shift]}
  insert: {in: [put, insert, fit], out: [slot, push]}
  open_drawer: {in: [open, pull open], out: [pull out, slide open]}
  open_door: {in: [open, pull open], out: [swing open]}
  close_drawer: {in: [close, shut, push in], out: [slide shut]}
  close_door: {in: [close, shut, push shut], out: [swing shut]}
  press: {in: [press, push, push down], out: [depress, hit]}
  wipe: {in: [wipe, clean], out: [scrub, rub]}
  wipe_spill: {in: [wipe, wipe up, clean], out: [mop up]}  # the wipe family's: a spill is wiped (or mopped) up

scenes:
  put_in_bowl:
    template: "Put the {color} block in the {bowl}"
    things:
      object: {phrase: "{color} block", library: state.block_object, name: block, role: task_object, on_table: true}
      reference: {phrase: "{bowl}", library: state.bowl_object, name: bowl, role: reference, on_table: true}
    verbs: {put: put}
    position: [object]
    plain:
      in: ["{Put} the {object} in the {reference}", "{Put} the {object} into the {reference}"]
      out: ["{Put} the {object} inside the {reference}"]
    reordered:
      in: ["Pick up the {object} and {put} it in the {reference}", "Into the {reference}, |{put} the {object}"]
      out: ["The {object} goes in the {reference}: |{put} it there", "Grab the {object}, then {put} it inside the {reference}"]

  put_both_in_bowl:
    template: "Put the {color_a} and the {color_b} block in the {bowl}"
    things:
      object_a: {phrase: "{color_a} block", library: state.block_object.block_a, name: block_a, role: task_object, on_table: true}
      object_b: {phrase: "{color_b} block", library: state.block_object.block_b, name: block_b, role: task_object, on_table: true}
      reference: {phrase: "{bowl}", library: state.bowl_object, name: bowl, role: reference, on_table: true}
    verbs: {put: put}
    position: [object_a]  # the first round's block: the second round's scene (block_a in the bowl) keeps no position
    plain:
      in: ["{Put} the {object_a} and the {object_b} in the {reference}", "{Put} the {object_a} and the {object_b} into the {reference}"]
      out: ["{Put} the {object_a} and the {object_b} inside the {reference}"]
    reordered:
      in: ["{Put} the {object_a}, then the {object_b}, in the {reference}", "Into the {reference}, |{put} the {object_a} and then the {object_b}"]
      out: ["The {object_a} and then the {object_b} go in the {reference}: |{put} them there in that order"]

  push_to_target:
    template: "Push the {object} onto the {target}"
    things:
      object: {phrase: "{object}", library: state.block_object, name: block, role: task_object, on_table: true}
      reference: {phrase: "{target}", library: state.target_object, name: target, role: reference, on_table: true}
    verbs: {push: push}
    position: [reference, object]
    plain:
      in: ["{Push} the {object} onto the {reference}", "{Push} the {object} until it is on the {reference}"]
      out: ["{Push} the {object} on top of the {reference}"]
    reordered:
      in: ["Onto the {reference}, |{push} the {object}", "Go to the {object} and {push} it onto the {reference}"]
      out: ["The {object} should end up on the {reference}: |{push} it there"]

  place_next_to:
    template: "Move the {object} next to the {target}"
    things:
      object: {phrase: "{object}", library: state.kind, name: object, role: task_object, on_table: true}
      reference: {phrase: "{target}", library: state.target, name: target, role: reference, on_table: true}
    verbs: {move: move}
    position: [reference, object]
    plain:
      in: ["{Move} the {object} next to the {reference}", "{Move} the {object} beside the {reference}"]
      out: ["{Move} the {object} alongside the {reference}"]
    reordered:
      in: ["Pick up the {object} and {move} it next to the {reference}", "Next to the {reference}, |{move} the {object}"]
      out: ["The {object} belongs beside the {reference}: |{move} it there"]

  insert_round_peg:
    template: "Put the round {color} peg into the round hole of the {box}"
    things:
      object: {phrase: "round {color} peg", library: state.peg_object, name: peg, role: task_object, on_table: true}
      board: {phrase: "{box}", library: state.box_object, name: box, role: reference}
    verbs: {insert: insert}
    position: [object]
    plain:
      in: ["{Insert} the {object} into the round hole of the {board}", "{Insert} the {object} in the round hole of the {board}"]
      out: ["{Insert} the {object} into the {board}'s round hole"]
    reordered:
      in: ["Pick up the {object} and {insert} it into the round hole of the {board}", "Into the round hole of the {board}, |{insert} the {object}"]
      out: ["The round hole of the {board} is for the {object}: |{insert} it there"]

  wipe_table:
    template: "Wipe the stain off the table with the {towel}"
    things:
      object: {phrase: "{towel}", library: config.towel_object, name: towel, role: task_object, on_table: true}
      reference: {phrase: "stain", library: "", category: stain, name: stain, role: reference, words: {in: [spill], out: [mess]}}
    verbs: {wipe: wipe}
    position: []
    plain:
      in: ["{Wipe} the {reference} off the table with the {object}", "{Wipe} the {reference} from the table with the {object}"]
      out: ["{Wipe} the {reference} off the tabletop with the {object}"]
    reordered:
      in: ["Using the {object}, |{wipe} the {reference} off the table", "Take the {object} and {wipe} the {reference} off the table with it"]
      out: ["With the {object} in the gripper, |{wipe} the {reference} off the table"]

  open_drawer:
    template: "Open the {which} drawer of the {cabinet}"
    things:
      object: {phrase: "{which} drawer", library: "", category: drawer, role: task_object}
      cabinet: {phrase: "{cabinet}", library: cabinet_drawers, name: cabinet, role: furniture}
    verbs: {open: open_drawer}
    position: []
    plain:
      in: ["{Open} the {object} of the {cabinet}", "{Open} the {object} belonging to the {cabinet}"]
      out: ["{Open} the {object} in the {cabinet}"]
    reordered:
      in: ["Go to the {cabinet} and {open} its {object}", "On the {cabinet}, |{open} the {object}"]
      out: ["The {object} of the {cabinet} needs opening: |{open} the {object}"]

  open_door:
    template: "Open the door of the {cabinet}"
    things:
      cabinet: {phrase: "{cabinet}", library: cabinet_door, name: cabinet, role: furniture}
    verbs: {open: open_door}
    position: []
    plain:
      in: ["{Open} the door of the {cabinet}", "{Open} the {cabinet}'s door"]
      out: ["{Open} the {cabinet} door"]
    reordered:
      in: ["Go to the {cabinet} and {open} its door", "On the {cabinet}, |{open} the door"]
      out: ["The door of the {cabinet} should be open: |{open} the door"]

  press_button:
    template: "Press the {button} on the panel"
    things:
      object: {phrase: "{button}", library: "", category: button, role: task_object}
      panel: {phrase: "panel", library: button_panel, name: panel, role: furniture}
    verbs: {press: press}
    position: [object]
    plain:
      in: ["{Press} the {object} on the {panel}", "{Press} the {object} of the {panel}"]
      out: ["{Press} the {object} found on the {panel}"]
    reordered:
      in: ["On the {panel}, |{press} the {object}", "Look at the {panel} and {press} the {object}"]
      out: ["The {panel} has buttons; |{press} the {object}"]

  drawer_then_place:
    template: "Open the drawer of the {cabinet} and put the {color} block in it"
    things:
      cabinet: {phrase: "{cabinet}", library: cabinet_drawers, name: cabinet, role: furniture}
      object: {phrase: "{color} block", library: state.block_object, name: block, role: task_object}
    verbs: {open: open_drawer, put: put}
    position: []
    plain:
      in: ["{Open} the drawer of the {cabinet} and {put} the {object} in it", "{Open} the drawer of the {cabinet}, then {put} the {object} in it"]
      out: ["{Open} the drawer of the {cabinet} and {put} the {object} inside it"]
    reordered:
      in: ["First {open} the drawer of the {cabinet}, then {put} the {object} in it", "After you {open} the drawer of the {cabinet}, |{put} the {object} in the drawer"]
      out: ["Start with the drawer of the {cabinet}: |{open} the drawer, then {put} the {object} inside it"]
