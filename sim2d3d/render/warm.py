"""`first_draw`: a process's first draw of a textured scene, done while a worker starts.

Under llvmpipe the first textured draw in a process costs about 0.15 s more than later ones (the
driver's one-time work), whatever the scene; a sweep or reward worker that draws this tiny scene
when it starts (`sweep.stages.warm_up`) takes that cost out of its first episode, so the episode's
timings and its `episode_timeout_s` budget are those of any other episode.
"""

from __future__ import annotations

import time

_SCENE_XML = """
<mujoco model="sim2d3d_first_draw">
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.7 0.8 0.9" rgb2="0.4 0.5 0.6" width="64" height="64"/>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.3 0.3 0.3" rgb2="0.2 0.2 0.2" width="64" height="64"/>
    <material name="floor" texture="checker" texrepeat="4 4"/>
  </asset>
  <worldbody>
    <light pos="0 0 2"/>
    <camera name="view" pos="0 -1 1" xyaxes="1 0 0 0 0.7 0.7"/>
    <geom type="plane" size="1 1 0.1" material="floor"/>
    <geom type="box" size="0.1 0.1 0.1" pos="0 0 0.1" rgba="0.8 0.3 0.2 1"/>
  </worldbody>
</mujoco>
"""


def first_draw(width: int = 64, height: int = 48) -> float:
    """Draws a tiny textured scene once (colour, depth, segmentation) in this process's GL context;
    returns the seconds it took."""
    import mujoco

    from sim2d3d.render.renderer import SceneRenderer

    t0 = time.perf_counter()
    model = mujoco.MjModel.from_xml_string(_SCENE_XML)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    with SceneRenderer(model, width, height) as renderer:
        renderer.render_all(data, "view")
    return time.perf_counter() - t0
