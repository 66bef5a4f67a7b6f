<!-- Replays an event bag into the reflection loop under simulated time:
     e2map_server (launch/e2map_server.launch, config/e2map_server.yaml) and the reflection
     node (launch/llm_bridge.launch, config/llm_bridge.yaml + config/llm_models.yaml), with
     /use_sim_time true and rosbag play publishing /clock.
       roslaunch test/bags/replay.launch bag:=$PWD/test/bags/danger_sign_event.bag
       roslaunch test/bags/replay.launch bag:=/path/to/my_event.bag journal:=/tmp/replay/reflections.jsonl
     bag:="" starts only the nodes (then run rosbag play -(-)clock by hand).
     test/README.md explains how to record a bag of your own. -->
<launch>
  <arg name="bag" default="" doc="absolute path of the bag to play; empty: do not start rosbag play"/>
  <arg name="rate" default="1.0" doc="rosbag play -r: playback speed factor"/>
  <arg name="delay" default="1.0" doc="rosbag play -d: s to wait after advertising the topics"/>
  <arg name="play_args" default="" doc="further rosbag play options, e.g. --wait-for-subscribers, -s 2, -u 4"/>
  <arg name="map" default="$(dirname)/../../config/maps/room/room.yaml" doc="E2Map directory or map_server .yaml"/>
  <arg name="objects" default="$(dirname)/../../config/maps/room/objects.yaml" doc="objects YAML with the labels (empty: none)"/>
  <arg name="models_config" default="$(dirname)/../../config/llm_models.yaml" doc="model settings per role"/>
  <arg name="backend" default="" doc="offline | openai | ollama for every role; empty: as in models_config"/>
  <arg name="journal" default="" doc="reflection journal (JSONL); empty: $ROS_HOME/e2map/reflections.jsonl"/>
  <arg name="output" default="screen"/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(dirname)/../../launch/e2map_server.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="objects" value="$(arg objects)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <include file="$(dirname)/../../launch/llm_bridge.launch">
    <arg name="goal_selector" value="false"/>
    <arg name="instruction" value="false"/>
    <arg name="models_config" value="$(arg models_config)"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="journal" value="$(arg journal)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <node if="$(eval arg('bag') != '')" pkg="rosbag" type="play" name="player" output="$(arg output)"
        args="--clock -d $(arg delay) -r $(arg rate) $(arg play_args) $(arg bag)"/>
</launch>
