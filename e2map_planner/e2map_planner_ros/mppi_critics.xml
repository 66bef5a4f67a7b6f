<class_libraries>
  <library path="lib/libe2map_mppi_critics">
    <class name="e2map_mppi/ConstraintCritic" type="e2map::mppi::ConstraintCritic" base_class_type="e2map::mppi::Critic">
      <description>MPPI critic: penalises velocities outside the configured limits.</description>
    </class>
    <class name="e2map_mppi/CostMapCritic" type="e2map::mppi::CostMapCritic" base_class_type="e2map::mppi::Critic">
      <description>MPPI critic: cost of the master-grid cells (emotion and obstacles) along each trajectory; lethal cells mark a collision.</description>
    </class>
    <class name="e2map_mppi/GoalCritic" type="e2map::mppi::GoalCritic" base_class_type="e2map::mppi::Critic">
      <description>MPPI critic: mean distance to the goal once the robot is near it.</description>
    </class>
    <class name="e2map_mppi/GoalAngleCritic" type="e2map::mppi::GoalAngleCritic" base_class_type="e2map::mppi::Critic">
      <description>MPPI critic: mean heading error to the goal orientation near the goal.</description>
    </class>
    <class name="e2map_mppi/PathFollowCritic" type="e2map::mppi::PathFollowCritic" base_class_type="e2map::mppi::Critic">
      <description>MPPI critic: distance of the trajectory end to a path point ahead of the furthest reached one.</description>
    </class>
    <class name="e2map_mppi/PathAlignCritic" type="e2map::mppi::PathAlignCritic" base_class_type="e2map::mppi::Critic">
      <description>MPPI critic: mean distance of the trajectory points to the path.</description>
    </class>
    <class name="e2map_mppi/PathAngleCritic" type="e2map::mppi::PathAngleCritic" base_class_type="e2map::mppi::Critic">
      <description>MPPI critic: turns the robot towards the path when it faces away from it.</description>
    </class>
    <class name="e2map_mppi/PreferForwardCritic" type="e2map::mppi::PreferForwardCritic" base_class_type="e2map::mppi::Critic">
      <description>MPPI critic: penalises reversing.</description>
    </class>
  </library>
</class_libraries>
