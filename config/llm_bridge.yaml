# Parameters of the LLM bridge nodes (e2map_llm_bridge/README.md has the full tables).
# Loaded by launch/llm_bridge.launch; each top-level key is one node's private namespace.
# The model backends themselves (per role: backend, model, temperature, timeouts, retries)
# are configured in config/llm_models.yaml (param models_config).

goal_selector:
  # map: set by the launch file (arg map): an E2Map directory with per-cell features
  backend: ""                  # "" = as in models_config; offline | openai | ollama for every role
  frame_id: map                # frame of the returned goal poses

reflection:
  backend: ""                  # "" = as in models_config; offline | openai | ollama
  image_topic: /camera/rgb/image_raw   # sensor_msgs/Image, any of rgb8 bgr8 rgba8 bgra8 mono8 mono16
  event_topic: /e2map/event
  reflection_topic: /e2map/reflection
  h: 1.0                       # s, frames I(t-h), I(t), I(t+h) are described
  frame_timeout: 5.0           # s (wall clock) to wait for the frame at t+h before using the newest one
  buffer_duration: 10.0        # s of camera frames kept in the ring buffer
  buffer_max_frames: 200       # at most this many frames kept
  update_service: /e2map_server/update_emotion  # "" = do not update the map (describe and score only)
  update_timeout: 5.0          # s to wait for the update service to appear
  use_object_label: true       # pass the event's object label to update_emotion ...
  label_fallback: true         # ... and retry without it if the server refuses the label
  journal: ""                  # JSONL journal file; "" = $ROS_HOME/e2map/reflections.jsonl; "none" = no journal
  save_images: true            # write the three frames as PNG files beside the journal
  max_queue: 10                # events waiting for reflection; more are answered "skipped"
  min_event_interval: 1.0      # s: an event of the same type and object within this of the last one is "skipped"

instruction:
  goal_service: /goal_selector/select_goals
  move_base_action: move_base  # move_base_msgs/MoveBaseAction server
  instruction_topic: /e2map/instruction
  event_topic: /e2map/event
  reflection_topic: /e2map/reflection
  on_event: resume             # resume: drive on to the same goal after the reflection; end: end the episode
  reflection_timeout: 30.0     # s (wall clock) to wait for the reflection on an event
  goal_timeout: 300.0          # s (ROS time) allowed per goal
  max_resumes: 3               # the episode ends at the (max_resumes+1)-th event
  server_timeout: 10.0         # s to wait for the goal selector and move_base to appear
  use_robot_pose: true         # give the goal selector the robot pose (tf map_frame -> robot_frame) as start
  map_frame: map
  robot_frame: base_link
