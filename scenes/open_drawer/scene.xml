<!-- open_drawer: the shared tabletop; the cabinet (carcass, drawers on slide joints, bar handles)
     and the distractors are added per seed by task.py (sizes, pose, layout and colours randomized). -->
<mujoco model="open_drawer">
  <include file="../../assets/tabletop/tabletop.xml"/>
</mujoco>
