<!-- push_to_target: the shared tabletop; the block, the target mat or coaster, the decoys and the
     clutter (all library objects) are added per seed by task.py (choices, colours and poses randomized). -->
<mujoco model="push_to_target">
  <include file="../../assets/tabletop/tabletop.xml"/>
</mujoco>
