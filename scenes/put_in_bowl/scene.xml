<!-- put_in_bowl: the shared tabletop; the bowl, the blocks (the named one and decoys) and the
     distractors are added per seed by task.py (colours, sizes and poses randomized). -->
<mujoco model="put_in_bowl">
  <include file="../../assets/tabletop/tabletop.xml"/>
</mujoco>
