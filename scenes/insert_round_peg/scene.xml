<!-- insert_round_peg: the shared tabletop; the shape board, the round peg, the square decoy and the
     distractors are added per seed by task.py (slot order, colours, sizes and poses randomized). -->
<mujoco model="insert_round_peg">
  <include file="../../assets/tabletop/tabletop.xml"/>
</mujoco>
