<!-- push_to_target: the shared tabletop; the block, the coloured marks (target + decoys) and the
     distractors are added per seed by task.py (sizes, poses and colours are randomized). -->
<mujoco model="push_to_target">
  <include file="../../assets/tabletop/tabletop.xml"/>
</mujoco>
