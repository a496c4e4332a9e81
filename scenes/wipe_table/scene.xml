<!-- wipe_table: the shared tabletop; the towel, the stain cells and the distractors are added per
     seed by task.py (their sizes and poses are randomized). -->
<mujoco model="wipe_table">
  <include file="../../assets/tabletop/tabletop.xml"/>
</mujoco>
