"""ROS-free parts of the evaluation (Kim et al. 2024, Table II, in the MuJoCo simulator):
instruction files, the success rule, scenario settings, and the report (eval.json -> eval.md
and plots). The rospy episode runner is test/nodes/eval_runner.py; tools/eval.sh runs it."""

SCENARIOS = ("static", "danger_sign", "human_wall", "dynamic_door")
METHODS = ("e2map", "vlmaps", "lm_nav")
