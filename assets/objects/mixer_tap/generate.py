"""Writes mixer_tap/object.yaml: a chrome single-lever mixer tap whose lever turns on a vertical hinge.

Run `python assets/objects/mixer_tap/generate.py` after changing a dimension here; the test
tests/test_turn.py checks the committed file is this script's output.

Tap frame: the origin at the centre of the plinth's bottom, the spout reaching along -x. The lever (part
`lever`, category lever) turns about the column's vertical axis (hinge range +-LEVER_RANGE_DEG); at 0 it
points along +x, away from the spout, and ends in an upright grip knob (a rubber-capped post) that a
top-down gripper closes round and carries along the arc: the knob's arc is the turn's 2D trace. The
hinge is damped with a little friction loss, so the lever stays where it is left. Collision: the plinth
and the column as cylinders, the spout as a box; the lever's hub and knob as cylinders, its arm a box.
"""

from __future__ import annotations

from sim2d3d.library.generated import object_text, r6, write_beside

PLINTH_R, PLINTH_H = 0.05, 0.012  # the round plinth on the table [m]
COLUMN_R, COLUMN_TOP = 0.02, 0.1  # the tap's body: radius, its top above the table [m]
SPOUT_Z, SPOUT_REACH = 0.075, 0.085  # the spout's height and reach along -x [m]
HUB_R, HUB_H = 0.022, 0.016  # the lever's hub on the column's top [m]
ARM_W, ARM_T = 0.014, 0.01  # the lever arm's width and thickness [m]
KNOB_AT = 0.095  # the knob's axis from the hinge [m]
KNOB_R, KNOB_H = 0.011, 0.055  # the grip knob: radius, height above the arm's bottom [m]
LEVER_RANGE_DEG = 100.0  # the hinge turns this far either way [deg]

CHROME = {"rgba": [0.8, 0.81, 0.84, 1], "specular": 0.9, "shininess": 0.9, "reflectance": 0.2,
          "texture": "brushed_metal", "params": {"color": [0.8, 0.81, 0.84]}}
STEEL = {"rgba": [0.55, 0.56, 0.58, 1], "specular": 0.6, "shininess": 0.6, "texture": "brushed_metal",
         "params": {"color": [0.55, 0.56, 0.58]}}
RUBBER = {"rgba": [0.12, 0.12, 0.13, 1], "specular": 0.1, "shininess": 0.1}


def _disc(r: float, z0: float, z1: float, bevel: float = 0.002) -> dict:
    """A bevelled upright cylinder from z0 to z1 as a revolved profile."""
    return {"revolve": {"profile_rz": [[0.0, r6(z0)], [r6(r), r6(z0)], [r6(r), r6(z1 - bevel)],
                                       [r6(r - bevel), r6(z1)], [0.0, r6(z1)]], "segments": 40}}


def _spout() -> dict:
    """The spout: a tube out of the column's side, bending down at its mouth."""
    x0, z = -COLUMN_R + 0.004, SPOUT_Z
    spine = [[x0, 0.0, z], [-0.045, 0.0, z + 0.004], [-0.07, 0.0, z], [-SPOUT_REACH, 0.0, z - 0.015],
             [-SPOUT_REACH - 0.004, 0.0, z - 0.03]]
    return {"loft": {"spine": [[r6(c) for c in p] for p in spine], "radii": [0.011, 0.01, 0.009, 0.0085, 0.0085],
                     "sides": 20}}


def lever() -> dict:
    """The lever part: hub, arm and grip knob (knob cap last), on the hinge at the column's top."""
    arm_len = KNOB_AT - HUB_R / 2
    arm_x = HUB_R / 2 + arm_len / 2
    knob_top = KNOB_H
    visual = [{"mesh": _disc(HUB_R, 0.0, HUB_H), "material": CHROME},
              {"mesh": {"rounded_box": {"size": [r6(arm_len), ARM_W, ARM_T], "radius": 0.003, "segments": 2}},
               "pos": [r6(arm_x), 0.0, r6(ARM_T / 2)], "material": CHROME},
              {"mesh": _disc(KNOB_R, 0.0, knob_top - 0.012), "pos": [KNOB_AT, 0.0, 0.0], "material": CHROME},
              {"mesh": _disc(KNOB_R + 0.001, knob_top - 0.012, knob_top, bevel=0.003), "pos": [KNOB_AT, 0.0, 0.0],
               "material": RUBBER}]
    collision = [{"type": "cylinder", "size": [HUB_R, r6(HUB_H / 2)], "pos": [0.0, 0.0, r6(HUB_H / 2)]},
                 {"type": "box", "size": [r6(arm_len / 2), ARM_W / 2, ARM_T / 2], "pos": [r6(arm_x), 0.0, r6(ARM_T / 2)]},
                 {"type": "cylinder", "size": [KNOB_R + 0.001, r6(knob_top / 2)], "pos": [KNOB_AT, 0.0, r6(knob_top / 2)]}]
    return {"name": "lever", "category": "lever", "pos": [0.0, 0.0, COLUMN_TOP],
            "joint": {"type": "hinge", "axis": [0, 0, 1], "range": [-LEVER_RANGE_DEG, LEVER_RANGE_DEG],
                      "damping": 0.3, "frictionloss": 0.05, "armature": 0.002},
            "mass": 0.08, "visual": visual, "collision": collision}


def definition() -> dict:
    visual = [{"mesh": _disc(PLINTH_R, 0.0, PLINTH_H, bevel=0.004), "material": STEEL},
              {"mesh": _disc(COLUMN_R, PLINTH_H - 0.001, COLUMN_TOP, bevel=0.001), "material": CHROME},
              {"mesh": _spout(), "material": CHROME}]
    spout_len = SPOUT_REACH + 0.004 - COLUMN_R
    collision = [{"type": "cylinder", "size": [PLINTH_R, PLINTH_H / 2], "pos": [0.0, 0.0, PLINTH_H / 2]},
                 {"type": "cylinder", "size": [COLUMN_R, r6(COLUMN_TOP / 2)], "pos": [0.0, 0.0, r6(COLUMN_TOP / 2)]},
                 {"type": "box", "size": [r6(spout_len / 2), 0.01, 0.02],
                  "pos": [r6(-COLUMN_R - spout_len / 2), 0.0, r6(SPOUT_Z - 0.012)]}]
    return {
        "category": "tap",
        "nouns": ["tap", "faucet", "mixer tap"],
        "adjectives": ["chrome", "metal"],
        "base": "fixed",
        "mass": 1.0,
        "friction": [0.8, 0.005, 0.0001],
        "visual": visual,
        "collision": collision,
        "parts": [lever()],
        "grasp": None,
    }


HEADER = ("# mixer_tap: a chrome single-lever mixer tap, the lever (knob 0.095 m out) on a vertical hinge at the\n"
          "# column's top, +-100 deg; written by generate.py beside it: edit that, not this\n")


def text() -> str:
    return object_text(HEADER, definition())


if __name__ == "__main__":
    write_beside(__file__, text())
