# A round (38 mm) or square (27 mm) peg, named by its colour and shape, seated in its hole of the wooden peg
# board (round 54 mm, square 34 mm); decoy pegs of other colours and shapes lie about.
family: insert
instruction: "Put the {peg} in the {hole} hole of the {receptacle}"
pegs: [peg, peg_square]
receptacles: [peg_board]
