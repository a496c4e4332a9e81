<!-- place_next_to: the shared tabletop; the item, the target, the decoy target and the
     distractors are added per seed by task.py (kinds, colours, sizes and poses randomized). -->
<mujoco model="place_next_to">
  <include file="../../assets/tabletop/tabletop.xml"/>
</mujoco>
