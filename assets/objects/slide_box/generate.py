"""Writes slide_box/object.yaml: a wooden box whose lid slides open along a rail, lifted by a peg knob.

Run `python assets/objects/slide_box/generate.py` after changing a dimension here; the test
tests/test_slide.py checks the committed file is this script's output.

Box frame: the origin at the centre of its bottom, the lid sliding along +x. The lid (part `lid`,
category lid) lies on the walls' top on a slide joint with range [0, TRAVEL] (0: shut); at 0 it covers the
box, opened it uncovers the box's -x end. Its upright peg knob stands KNOB_X from the lid's centre, over
the box at any opening: the top-down gripper closes round it and carries it along the rail (the slide's
2D trace is the knob's straight path). The joint is damped with friction loss, so the lid stays where it
is left. Collision: the floor and four walls as boxes; the lid's panel a box, its knob a cylinder (last).
"""

from __future__ import annotations

from sim2d3d.library.generated import object_text, r6, write_beside

LENGTH, WIDTH, HEIGHT = 0.2, 0.13, 0.06  # the box's outside, along the rail, across it, up to the walls' top [m]
WALL, FLOOR = 0.01, 0.008  # wall and floor thickness [m]
LID_T = 0.008  # the lid's thickness [m]
TRAVEL = 0.12  # how far the lid slides open [m]
KNOB_X = -0.065  # the knob's axis from the lid's centre along the rail [m]
KNOB_R, KNOB_H = 0.011, 0.045  # the peg knob: radius, height above the lid's top [m]

WOOD = {"rgba": [0.72, 0.52, 0.33, 1], "specular": 0.25, "shininess": 0.35, "texture": "wood", "seed": 57,
        "params": {"color": [0.72, 0.52, 0.33], "dark": [0.52, 0.35, 0.2], "planks": 1, "rings": 5.0}}
LID_WOOD = {"rgba": [0.8, 0.63, 0.42, 1], "specular": 0.3, "shininess": 0.4, "texture": "wood", "seed": 58,
            "params": {"color": [0.8, 0.63, 0.42], "dark": [0.6, 0.44, 0.27], "planks": 1, "rings": 4.0}}
INSIDE = {"rgba": [0.35, 0.12, 0.12, 1], "specular": 0.05, "shininess": 0.05}  # a felt lining
KNOB = {"rgba": [0.25, 0.16, 0.1, 1], "specular": 0.4, "shininess": 0.5}  # a dark turned-wood peg


def _slab(size, pos, material: dict, radius: float = 0.002) -> dict:
    return {"mesh": {"rounded_box": {"size": [r6(s) for s in size], "radius": radius, "segments": 2}},
            "pos": [r6(p) for p in pos], "material": material}


def _box(size, pos) -> dict:
    return {"type": "box", "size": [r6(s / 2) for s in size], "pos": [r6(p) for p in pos]}


def _pieces() -> list[tuple]:
    """(full size, centre) of the floor and the four walls."""
    inner_l, wall_h = LENGTH - 2 * WALL, HEIGHT - FLOOR
    z = FLOOR + wall_h / 2
    return [((LENGTH, WIDTH, FLOOR), (0.0, 0.0, FLOOR / 2)),
            ((LENGTH, WALL, wall_h), (0.0, (WIDTH - WALL) / 2, z)), ((LENGTH, WALL, wall_h), (0.0, -(WIDTH - WALL) / 2, z)),
            ((WALL, WIDTH - 2 * WALL, wall_h), ((LENGTH - WALL) / 2, 0.0, z)),
            ((WALL, WIDTH - 2 * WALL, wall_h), (-(LENGTH - WALL) / 2, 0.0, z)),
            ((inner_l, WIDTH - 2 * WALL, 0.001), (0.0, 0.0, FLOOR + 0.0005))]  # the lining (drawn only)


def lid() -> dict:
    """The lid part: the panel, the peg knob (its turned cap last), on the slide at the walls' top."""
    top = KNOB_H + LID_T
    peg = {"revolve": {"profile_rz": [[0.0, LID_T - 0.001], [KNOB_R, LID_T - 0.001], [KNOB_R, r6(top - 0.006)],
                                      [r6(KNOB_R + 0.002), r6(top - 0.004)], [r6(KNOB_R + 0.001), top], [0.0, top]],
                       "segments": 32}}
    visual = [_slab((LENGTH, WIDTH, LID_T), (0.0, 0.0, LID_T / 2), LID_WOOD),
              {"mesh": peg, "pos": [KNOB_X, 0.0, 0.0], "material": KNOB}]
    collision = [_box((LENGTH, WIDTH, LID_T), (0.0, 0.0, LID_T / 2)),
                 {"type": "cylinder", "size": [r6(KNOB_R + 0.001), r6(top / 2)], "pos": [KNOB_X, 0.0, r6(top / 2)]}]
    return {"name": "lid", "category": "lid", "pos": [0.0, 0.0, HEIGHT],
            "joint": {"type": "slide", "axis": [1, 0, 0], "range": [0.0, TRAVEL], "damping": 3.0,
                      "frictionloss": 0.5, "armature": 0.01},
            "mass": 0.1, "visual": visual, "collision": collision}


def definition() -> dict:
    pieces = _pieces()
    visual = [_slab(s, p, WOOD) for s, p in pieces[:-1]] + [_slab(*pieces[-1], INSIDE, radius=0.0004)]
    return {
        "category": "box",
        "nouns": ["box", "pencil box", "keepsake box"],
        "adjectives": ["wooden"],
        "base": "fixed",
        "mass": 1.0,
        "friction": [0.8, 0.005, 0.0001],
        "visual": visual,
        "collision": [_box(s, p) for s, p in pieces[:-1]],
        "parts": [lid()],
        "grasp": None,
    }


HEADER = (f"# slide_box: a wooden box whose lid slides {TRAVEL} m open along +x on a rail, lifted by a peg knob;\n"
          "# written by generate.py beside it: edit that, not this\n")


def text() -> str:
    return object_text(HEADER, definition())


if __name__ == "__main__":
    write_beside(__file__, text())
