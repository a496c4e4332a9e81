"""What `perturb.appearance` recolours in each scene, which colours it must avoid, and how it rewords.

A scene's `Plan` names its targets (the object the instruction acts on, its materials as the scene built
them, its colour now) and a `reword` that words the instruction (from the scene's own template) and the
episode's attributes for the new colours. What appearance means per scene:

- put_in_bowl, push_to_target, insert_round_peg, drawer_then_place, wipe_table: the named block / box /
  peg / towel; its colour word in the instruction is replaced (push_to_target's material word too).
- put_both_in_bowl: both named blocks, each a different new colour.
- place_next_to: the item (its library colour); the instruction, which named it by its noun only, names
  its new colour ("the teal sponge").
- press_button: the named button's cap (its phrase becomes "<colour> button": no other cap has it).
- open_drawer: the cabinet's drawer fronts (one material: all of them) and its carcass when wooden, in
  the tinted wood grain; the instruction names the drawer's colour ("the left teal drawer").
- open_door: the door (frame and panel); the instruction names it ("the teal door").
- a pick_place family task (sim2d3d.families): the item; the instruction names its new colour (the
  stack, pick_up and push_to families' too).
- a press family task: the named button's cap; "the red button" becomes "the teal button", "the left
  button" "the left teal button" (no other cap has the new colour).
- an open / close family task: a drawer unit's fronts, as open_drawer's ("the top teal drawer"), or the
  cupboard's door, as open_door's ("the teal door").
- a turn or slide family task: the part it moves (a tap's chrome lever, a box's wooden lid); the
  instruction names it by its new colour ("the teal lever", "the teal lid").
- a wipe family task: the tool (sponge, towel); the instruction names its new colour ("the teal sponge").
- an insert family task: the named peg, as insert_round_peg's ("the teal square peg").

A new colour avoids the colours of the target's same-category objects (decoys, clutter) and of the
reference the instruction names (the bowl, the board, the mat): by name and by `MIN_DELTA_E`.
"""

from __future__ import annotations

import dataclasses
import re
from typing import Callable, NamedTuple, Sequence

from sim2d3d.library import catalog, schema
from sim2d3d.perturb.appearance_paint import SWAPPABLE, Paint
from sim2d3d.tasks import palette
from sim2d3d.tasks.button_panel import library_pieces
from sim2d3d.tasks.cabinet_look import WOODS, finish_materials
from sim2d3d.tasks.cupboard import finish_material
from sim2d3d.tasks.library_objects import COLOUR_WORDS, MATERIAL_WORDS, colour_of
from sim2d3d.tasks.scene_objects import placed_category


class Target(NamedTuple):
    """One object to recolour: its scene-object name and category, its colour word and rgb now, the
    materials drawing it, whether its material may swap, and the (name, rgb) colours it must avoid."""

    object: str
    category: str
    colour: str
    rgb: tuple
    paints: tuple
    swappable: bool
    avoid: tuple


class Choice(NamedTuple):
    """What a target became: its colour word and its material word ("" when the material did not swap)."""

    colour: str
    material: str


class Plan(NamedTuple):
    """A scene's targets, its own colours (levels 1-2 draw from them) and `reword(choices)`, which sets
    the episode's instruction and attributes (and state, where it records colours) for `choices`."""

    targets: tuple
    colours: tuple
    reword: Callable[[Sequence[Choice]], None]


def main_rgb(obj: str) -> tuple:
    """The rgb of library object `obj`'s main material (its first visual piece's)."""
    return tuple(float(x) for x in catalog.load(obj).visual[0].material.rgba[:3])


def colour_rgb(name: str, obj: str) -> tuple:
    """The rgb a scene draws colour `name` with on library object `obj`: the palette's, else the object's own."""
    return tuple(float(x) for x in palette.COLORS[name]) if name in palette.COLORS else main_rgb(obj)


def library_target(name: str, obj: str, colour: str, avoid, category: str | None = None) -> Target:
    """Library object `obj` built as body `name` in palette `colour` ("": its own colours)."""
    d = catalog.load(obj)
    built = (catalog.tinted(d, palette.rgba(colour)) if colour in palette.COLORS else d).visual[0].material
    paint = Paint(f"{name}/material0", built, d.visual[0].material)
    return Target(name, category or d.category, colour or colour_of(obj), colour_rgb(colour, obj) if colour else
                  main_rgb(obj), (paint,), built.texture in SWAPPABLE, tuple(avoid))


def placed_avoid(placed, category: str) -> list:
    """(colour, rgb) of the placed objects (decoys, clutter) of `category`."""
    out = []
    for p in placed:
        if placed_category(p.shape) == category and p.color:
            lib = p.shape in catalog.names()
            if p.color in palette.COLORS or lib:
                out.append((p.color, colour_rgb(p.color, p.shape) if lib else palette.COLORS[p.color]))
    return out


def reference_avoid(words: str, obj: str) -> list:
    """(colour, rgb) of a reference the instruction names as `words` ("green ceramic bowl"), library object `obj`."""
    colour = next((w for w in words.split() if w in COLOUR_WORDS), "")
    return [(colour, colour_rgb(colour, obj))] if colour else []


def phrase(obj: str, colour: str, material: str = "") -> str:
    """`describe`'s words for `obj` in `colour`, its material adjective replaced by `material` when given."""
    d = catalog.load(obj)
    own = next((a for a in d.adjectives if a in MATERIAL_WORDS), "")
    return " ".join(w for w in (colour, material or own, d.nouns[0]) if w)


def _colours(task) -> tuple:
    return tuple(k for k in getattr(task.config, "colors", palette.COLORS) if k in palette.COLORS)


def _material_from_data(d: dict) -> schema.Material:
    """object.yaml material data as `schema.Material` (lists frozen to tuples, as the schema does)."""
    freeze = (lambda v: tuple(freeze(x) for x in v) if isinstance(v, list) else v)
    m = schema.Material()
    return schema.Material(rgba=tuple(d["rgba"]), specular=d.get("specular", m.specular),
                           shininess=d.get("shininess", m.shininess), reflectance=d.get("reflectance", m.reflectance),
                           texture=d.get("texture"), seed=d.get("seed", 0), size=d.get("size", 256),
                           texrepeat=tuple(d.get("texrepeat", (1, 1))),
                           params=tuple(sorted((k, freeze(v)) for k, v in d.get("params", {}).items())))


def _push_to_target(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    obj = s.block_object
    cat = catalog.load(obj).category
    avoid = placed_avoid((*s.decoys, *s.distractors), cat) + reference_avoid(a["target"], s.target_object)

    def reword(ch):
        thing = phrase(obj, ch[0].colour, ch[0].material)
        ep.instruction = c.instruction.format(object=thing, target=a["target"])
        ep.attributes = {**a, "color": ch[0].colour, "object": thing}
    return Plan((library_target("block", obj, a["color"], avoid, cat),), _colours(task), reword)


def _put_in_bowl(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    avoid = placed_avoid((*s.decoys, *s.distractors), "block") + reference_avoid(a["bowl"], s.bowl_object)

    def reword(ch):
        ep.instruction = c.instruction.format(color=ch[0].colour, bowl=a["bowl"])
        ep.attributes = {**a, "color": ch[0].colour}
    return Plan((library_target("block", s.block_object, a["color"], avoid, "block"),), _colours(task), reword)


def _put_both_in_bowl(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    avoid = placed_avoid((*s.decoys, *s.distractors), "block") + reference_avoid(a["bowl"], s.bowl_object)
    old = {"block_a": a["color_a"], "block_b": a["color_b"]}
    targets = tuple(library_target(b, s.block_object[b], old[b], avoid + [
        (old[o], colour_rgb(old[o], s.block_object[o])) for o in old if o != b], "block") for b in old)

    def reword(ch):
        ep.instruction = c.instruction.format(color_a=ch[0].colour, color_b=ch[1].colour, bowl=a["bowl"])
        ep.attributes = {**a, "color_a": ch[0].colour, "color_b": ch[1].colour}
    return Plan(targets, _colours(task), reword)


def _insert_round_peg(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    avoid = placed_avoid((*s.decoys, *s.distractors), "peg") + reference_avoid(a["box"], s.box_object)

    def reword(ch):
        ep.instruction = c.instruction.format(color=ch[0].colour, box=a["box"])
        ep.attributes = {**a, "color": ch[0].colour}
    return Plan((library_target("peg", s.peg_object, a["color"], avoid, "peg"),), _colours(task), reword)


def _place_next_to(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    cat = catalog.load(s.kind).category
    avoid = (placed_avoid(s.distractors, cat) + reference_avoid(a["target"], s.target)
             + reference_avoid(s.decoy_words, s.decoy))

    def reword(ch):
        thing = f"{ch[0].colour} {a['object']}"
        ep.instruction = c.instruction.format(object=thing, target=a["target"])
        ep.attributes = {**a, "object": thing, "color": ch[0].colour}
    return Plan((library_target("object", s.kind, "", avoid, cat),), _colours(task), reword)


def _wipe_table(task, ep) -> Plan:
    a, c = dict(ep.attributes), task.config
    obj = c.towel_object

    def reword(ch):
        towel = phrase(obj, ch[0].colour)
        ep.instruction = c.instruction.format(towel=towel, color=ch[0].colour)
        ep.attributes = {**a, "color": ch[0].colour, "towel": towel}
    return Plan((library_target("towel", obj, a["color"], ()),), _colours(task), reword)


def _drawer_then_place(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    avoid = placed_avoid(s.distractors, "block")

    def reword(ch):
        ep.instruction = c.instruction.format(color=ch[0].colour, cabinet=a["cabinet"])
        ep.attributes = {**a, "block_color": ch[0].colour}
        ep.state = dataclasses.replace(ep.state, color=ch[0].colour)
    return Plan((library_target("block", s.block_object, s.color, avoid, "block"),), _colours(task), reword)


def _press_button(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    t, old = s.target, s.colors[s.target]
    cap = library_pieces().button.visual[0].material._replace(rgba=tuple(palette.rgba(old)))
    avoid = tuple((col, palette.COLORS[col]) for k, col in enumerate(s.colors) if k != t)
    target = Target(f"button{t}", "button", old, palette.COLORS[old], (Paint(f"panel/button{t}/material0", cap),),
                    False, avoid)

    def reword(ch):
        colours = tuple(ch[0].colour if k == t else col for k, col in enumerate(s.colors))
        button = f"{ch[0].colour} button"  # no other cap has the new colour
        ep.instruction = c.instruction.format(button=button)
        ep.attributes = {**a, "color": ch[0].colour, "button": button}
        ep.state = dataclasses.replace(ep.state, colors=colours)
    return Plan((target,), _colours(task), reword)


def _open_drawer(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    mats = finish_materials(s.finish)
    paints = (Paint("cabinet/front", mats["front"]),) + (
        (Paint("cabinet/carcass", mats["carcass"]),) if s.finish.carcass == "wood" else ())
    target = Target(f"drawer_{s.which}", "drawer", s.finish.wood, WOODS[s.finish.wood][0], paints, False, ())

    def reword(ch):
        ep.instruction = c.instruction.format(which=f"{s.which} {ch[0].colour}", cabinet=a["cabinet"])
        ep.attributes = {**a, "drawer_color": ch[0].colour}
    return Plan((target,), _colours(task), reword)


def _open_door(task, ep) -> Plan:
    s, a = ep.state, dict(ep.attributes)
    door = s.look.door
    target = Target("door", "door", door.word, tuple(door.color),
                    (Paint("cabinet/door/material0", _material_from_data(finish_material("door", door))),), False, ())
    said = ep.instruction

    def reword(ch):
        if len(re.findall(r"\bdoor\b", said)) != 1:
            raise ValueError(f"perturb.appearance: open_door's instruction must say 'door' once, got {said!r}")
        ep.instruction = re.sub(r"\bdoor\b", f"{ch[0].colour} door", said)
        ep.attributes = {**a, "door_color": ch[0].colour}
    return Plan((target,), _colours(task), reword)


PLANS = {"push_to_target": _push_to_target, "put_in_bowl": _put_in_bowl, "put_both_in_bowl": _put_both_in_bowl,
         "insert_round_peg": _insert_round_peg, "place_next_to": _place_next_to, "wipe_table": _wipe_table,
         "drawer_then_place": _drawer_then_place, "press_button": _press_button, "open_drawer": _open_drawer,
         "open_door": _open_door}
"""Each scene's plan (scene name -> plan(task, episode))."""


def _pick_place(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    cat = catalog.load(s.item).category
    avoid = placed_avoid(s.distractors, cat) + reference_avoid(a["reference"], s.reference)

    def reword(ch):
        thing = phrase(s.item, ch[0].colour)
        ep.instruction = c.instruction.format(item=thing, relation=a["relation"], reference=a["reference"])
        ep.attributes = {**a, "item": thing, "color": ch[0].colour}
    return Plan((library_target("item", s.item, s.item_colour, avoid, cat),), _colours(task), reword)


def _pick_up(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    cat = catalog.load(s.item).category

    def reword(ch):
        thing = phrase(s.item, ch[0].colour)
        ep.instruction = c.instruction.format(item=thing)
        ep.attributes = {**a, "item": thing, "color": ch[0].colour}
    return Plan((library_target("item", s.item, s.item_colour, placed_avoid(s.distractors, cat), cat),),
                _colours(task), reword)


def _press(task, ep) -> Plan:
    s, a, c = ep.state, dict(ep.attributes), task.config
    t, old, part = s.target, s.colours[s.target], s.parts[s.target]
    caps = {p.name: p.visual[0].material for p in catalog.load(c.panel).parts}
    cap = caps[part]
    others = tuple((col, tuple(float(x) for x in caps[n].rgba[:3])) for n, col in zip(s.parts, s.colours) if n != part)
    rgb = tuple(float(x) for x in cap.rgba[:3])
    target = Target(part, "button", old, rgb, (Paint(f"panel/{part}/material0", cap),), False, others)

    def reword(ch):
        new = ch[0].colour
        button = f"{new} button" if c.naming == "colour" else f"{s.places[t]} {new} button"
        ep.instruction = c.instruction.format(button=button)
        ep.attributes = {**a, "color": new, "button": button}
        colours = tuple(new if k == t else col for k, col in enumerate(s.colours))
        ep.state = dataclasses.replace(ep.state, colours=colours, phrase=button)
    return Plan((target,), _colours(task), reword)


def _open_close(task, ep) -> Plan:
    """The open / close family: a drawer unit's fronts (one material: all of them; "the top teal
    drawer"; the carcass keeps the wood or paint the unit is named by), or the cupboard's door ("the teal door"), as open_drawer and open_door recolour theirs."""
    s, a, c = ep.state, dict(ep.attributes), task.config
    u = s.unit
    if u.part == "drawer":
        # the fronts alone: the unit's name says its carcass' wood or paint, which stays
        paints = (Paint("cabinet/front", finish_materials(u.look)["front"]),)
        place = u.places[s.target]
        target = Target(f"drawer_{place}", "drawer", u.look.wood, WOODS[u.look.wood][0], paints, False, ())
        said = lambda colour: f"{place} {colour} drawer"  # noqa: E731
    else:
        door = u.look.door
        target = Target("door", "door", door.word, tuple(door.color),
                        (Paint("cabinet/door/material0", _material_from_data(finish_material("door", door))),),
                        False, ())
        said = lambda colour: f"{colour} door"  # noqa: E731

    def reword(ch):
        ep.instruction = c.instruction.format(part=said(ch[0].colour), cabinet=u.words)
        ep.attributes = {**a, "part": said(ch[0].colour), "part_color": ch[0].colour}
    return Plan((target,), _colours(task), reword)


PART_COLOUR_WORDS = {"turn": "grey", "slide": "brown"}
"""What a person calls the colour of the part the family moves, as the library draws it (the tap's
chrome lever, the box's wooden lid)."""


def _moved_part(task, ep) -> Plan:
    """The turn and slide families: the moved part's main material (its first drawn piece's, and every
    piece's that shares it: the lever's hub, arm and knob post; the lid's panel); the instruction names
    the part by its new colour ("the teal lever", "the teal lid")."""
    a = dict(ep.attributes)
    part = task.knob_part()
    main = part.visual[0].material
    target = Target(part.category, part.category, PART_COLOUR_WORDS[task.family], tuple(float(x) for x in main.rgba[:3]),
                    (Paint(f"{task.body_name}/{part.name}/material0", main),), False, ())

    def reword(ch):
        said = f"{ch[0].colour} {part.category}"
        ep.instruction = task.say(ep.state.words, said)
        ep.attributes = {**a, "part": said, "part_color": ch[0].colour}
    return Plan((target,), _colours(task), reword)


def _sequence(task, ep) -> Plan:
    """The sequence family: its first step's family plan on that step (`families.sequence`), the step's
    sentence reworded inside the whole instruction."""
    s, a = ep.state, dict(ep.attributes)
    own = {k[len("step1_"):]: v for k, v in a.items() if k.startswith("step1_")}  # the step's own words
    step, view = task.steps[0], dataclasses.replace(task.view(ep, 0), instruction=s.sentences[0], attributes=own)
    inner = FAMILY_PLANS[step.family](step, view)

    def reword(ch):
        inner.reword(ch)
        ep.instruction = task.sentence((view.instruction, *s.sentences[1:]))
        ep.attributes = {**a, **{f"step1_{k}": v for k, v in view.attributes.items()}}
        ep.state = dataclasses.replace(s, steps=(view.state, *s.steps[1:]),
                                       sentences=(view.instruction, *s.sentences[1:]))
    return Plan(inner.targets, inner.colours, reword)


def _wipe(task, ep) -> Plan:
    """The wipe family: the tool, tinted; the instruction names its new colour."""
    s, a, c = ep.state, dict(ep.attributes), task.config
    cat = catalog.load(s.tool).category
    avoid = placed_avoid(s.distractors, cat) + reference_avoid(a["reference"], s.reference)

    def reword(ch):
        tool = phrase(s.tool, ch[0].colour)
        ep.instruction = c.instruction.format(spill=a["spill"], relation=a.get("relation", ""),
                                              reference=a["reference"], tool=tool)
        ep.attributes = {**a, "tool": tool, "color": ch[0].colour}
    return Plan((library_target("tool", s.tool, s.tool_colour, avoid, cat),), _colours(task), reword)


def _insert(task, ep) -> Plan:
    """The insert family: the named peg, as insert_round_peg's; the instruction names its new colour."""
    s, a, c = ep.state, dict(ep.attributes), task.config
    avoid = placed_avoid((*s.decoys, *s.distractors), "peg") + reference_avoid(a["receptacle"], s.receptacle)

    def reword(ch):
        peg = f"{ch[0].colour} {a['hole']} peg"  # the hole's word is the peg's shape word
        ep.instruction = c.instruction.format(peg=peg, hole=a["hole"], receptacle=a["receptacle"])
        ep.attributes = {**a, "peg": peg, "color": ch[0].colour}
    return Plan((library_target("peg", s.peg, s.peg_colour, avoid, "peg"),), _colours(task), reword)


FAMILY_PLANS = {"pick_place": _pick_place, "stack": _pick_place, "pick_up": _pick_up, "push_to": _pick_place,
                "press": _press, "open": _open_close, "close": _open_close, "turn": _moved_part,
                "slide": _moved_part, "sequence": _sequence, "wipe": _wipe, "insert": _insert}
"""Each family's plan (family name -> plan(task, episode)), for the tasks declared from it."""


def plan_for(task, episode) -> Plan:
    """The appearance plan of `task`'s episode (its scene's, else its family's); ValueError for a scene
    without one."""
    make = PLANS.get(task.name) or FAMILY_PLANS.get(getattr(task, "family", ""))
    if make is None:
        raise ValueError(f"perturb.appearance: scene {task.name!r} has no appearance target ({', '.join(PLANS)})")
    return make(task, episode)
