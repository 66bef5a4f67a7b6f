# Parameters of the e2map_navigation node (private namespace), e2map_planner/README.md
# has the full table. The layered costmap is loaded from config/costmap.yaml into ~costmap.
base_global_planner: e2map_planner/DStarPlanner   # or e2map_planner/AStarPlanner, e2map_planner/OmplPlanner
base_local_planner: e2map_planner/MppiController
controller_frequency: 10.0      # Hz (the authors' MPPI rate)
planner_frequency: 0.0          # Hz; 0 = plan on a new goal, on a cost change near the path, on failure
costmap_update_frequency: 5.0   # Hz
planner_patience: 5.0           # s without a valid plan before the goal is aborted
controller_patience: 3.0        # s without a valid command before the goal is aborted
xy_goal_tolerance: 0.3          # m (goals within 0.3 m count as reached, Kim et al. 2024)
yaw_goal_tolerance: 0.3         # rad, only with use_goal_yaw
use_goal_yaw: false
replan_distance: 0.5            # m, cost changes this close to the path trigger a replan
plan_tolerance: 0.0             # m, a blocked goal may move to the nearest free cell this close
odom_topic: odom

# D* Lite (Koenig & Likhachev 2002) with emotion as additive cost.
DStarPlanner:
  cost_weight: 25.0             # edge cost = length * (1 + cost_weight * cost / 252); emotion must outweigh a detour
  lethal_cost: 253              # inscribed and lethal cells are impassable
  allow_unknown: false
  replan_fraction: 0.05         # > 5 % of the cells changed: plan from scratch
  goal_vicinity_cells: 5.0      # a change within 5 cells of the goal: plan from scratch
  start_tolerance: 0.2          # m, a blocked start moves to the nearest free cell this close

AStarPlanner:
  cost_weight: 25.0
  lethal_cost: 253
  start_tolerance: 0.2

OmplPlanner:
  planner: rrtstar              # rrtstar, informed_rrtstar, prmstar
  time_limit: 0.5               # s per plan (anytime)
  cost_weight: 25.0
  lethal_cost: 253
  seed: 1
  start_tolerance: 0.2

# MPPI (Williams et al. 2017), the authors' preset: 2000 samples x 15 steps, dt 0.1 s, lambda 3.
MppiController:
  preset: authors
  motion_model: diff_drive
  vx_max: 0.5                   # m/s
  vx_min: -0.2                  # m/s
  wz_max: 1.9                   # rad/s
  seed: 7                       # fixed noise seed (reproducible runs)
  visualize_samples: 100        # sampled trajectories drawn on ~MppiController/trajectories
