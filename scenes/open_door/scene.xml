<!-- open_door: the shared tabletop; the cabinet (carcass, a hinged door with a bar handle)
     and the distractors are added per seed by task.py (sizes, pose, and colours randomized). -->
<mujoco model="open_door">
  <include file="../../assets/tabletop/tabletop.xml"/>
</mujoco>
