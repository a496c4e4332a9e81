<!-- press_button: the shared tabletop; the button panel (2-4 spring-loaded buttons of different
     colours) and the distractors are added per seed by task.py (sizes, poses and colours vary). -->
<mujoco model="press_button">
  <include file="../../assets/tabletop/tabletop.xml"/>
</mujoco>
