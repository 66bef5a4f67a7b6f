<class_libraries>
  <library path="lib/libe2map_planner_plugins">
    <class name="e2map_planner/DStarPlanner" type="e2map::DStarPlannerPlugin" base_class_type="e2map::GlobalPlanner">
      <description>Global planner: incremental D* Lite (Koenig and Likhachev 2002) on the layered costmap; only changed cells are repaired.</description>
    </class>
    <class name="e2map_planner/AStarPlanner" type="e2map::AStarPlannerPlugin" base_class_type="e2map::GlobalPlanner">
      <description>Global planner: A* on the layered costmap with the same edge cost as D* Lite, from scratch every time.</description>
    </class>
    <class name="e2map_planner/OmplPlanner" type="e2map::OmplPlannerPlugin" base_class_type="e2map::GlobalPlanner">
      <description>Global planner: OMPL RRT*, Informed RRT* or PRM* with a cost-map objective, for comparison.</description>
    </class>
    <class name="e2map_planner/MppiController" type="e2map::MppiControllerPlugin" base_class_type="e2map::LocalController">
      <description>Local controller: MPPI (Williams et al. 2017) following the global plan over the emotion cost map.</description>
    </class>
    <class name="e2map_planner/ClearCostmapRecovery" type="e2map::ClearCostmapRecovery" base_class_type="e2map::RecoveryBehavior">
      <description>Recovery: clears costmap layers (default: the obstacle layer).</description>
    </class>
    <class name="e2map_planner/RotateRecovery" type="e2map::RotateRecovery" base_class_type="e2map::RecoveryBehavior">
      <description>Recovery: rotates in place (a full turn by default).</description>
    </class>
    <class name="e2map_planner/BackUpRecovery" type="e2map::BackUpRecovery" base_class_type="e2map::RecoveryBehavior">
      <description>Recovery: drives straight back a short distance.</description>
    </class>
  </library>
</class_libraries>
