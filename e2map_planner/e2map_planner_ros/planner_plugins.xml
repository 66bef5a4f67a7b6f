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
  </library>
</class_libraries>
