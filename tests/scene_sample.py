"""The scenes the per-scene tests run: every hand-written scene (scenes/<name>/task.py) and a named
sample of the tasks declared as data (scenes/<name>/task.yaml), one per kind of relation test: inside
a container, a side relation read in the camera's view, and the family's random draw. Each declared
task would add to every per-scene test; tests/test_families.py builds and runs every one of them once."""

from sim2d3d.tasks.registry import declared_names, scene_names

FAMILY_SAMPLE = ("put_block_in_basket", "put_mug_left_of_bowl", "pick_place_random")
"""The declared tasks the per-scene tests run."""
HAND_WRITTEN = tuple(n for n in scene_names() if n not in declared_names())
"""Every hand-written scene."""
SCENES = tuple(sorted(HAND_WRITTEN + FAMILY_SAMPLE))
"""What a per-scene test parametrizes over."""
SEEDED = tuple(sorted(HAND_WRITTEN + ("pick_place_random",)))
"""What the sampled-seed expert and do-nothing tests (tests/test_scenes.py) run: the family once, by its
random draw (the sampled-seed oracle test runs the hand-written scenes); every hand-written scene's rates
on 30 held-out seeds are a sweep (docs/tasks.md); each declared task's expert and
oracle rates are a sweep (docs/tasks.md), the oracle on the sample runs in test_progress / test_perturb_stack."""
