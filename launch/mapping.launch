<!-- The map builder live: RGB-D + tf -> E2Map (config/mapping.yaml), optionally fed by a bag.
     roslaunch launch/mapping.launch output:=/tmp/room_e2map bag:=/tmp/mapping.bag rviz:=true
     roslaunch launch/mapping.launch output:=/tmp/room_e2map sim:=true   (drive the robot yourself: /cmd_vel)
     The map is saved to $(arg output) on shutdown and by: rosservice call /map_builder/save "path: ''" -->
<launch>
  <arg name="output" default="" doc="E2Map directory written on shutdown and by ~save"/>
  <arg name="settings" default="$(dirname)/../config/mapping.yaml" doc="mapping settings YAML"/>
  <arg name="encoder" default="labels" doc="pixel encoder: labels (offline default) or onnx"/>
  <arg name="encoder_model" default="" doc="onnx: model directory with encoder.yaml"/>
  <arg name="bag" default="" doc="play this bag with --clock into the builder (empty: live topics)"/>
  <arg name="rate" default="1.0" doc="rosbag play rate"/>
  <arg name="sim" default="false" doc="also start the MuJoCo simulator (launch/sim.launch)"/>
  <arg name="rviz" default="false" doc="start rviz with config/mapping.rviz"/>
  <arg name="output_mode" default="screen"/>

  <param name="use_sim_time" value="true" if="$(eval bag != '' or sim)"/>

  <include if="$(arg sim)" file="$(dirname)/sim.launch"/>

  <node pkg="e2map_llm_bridge" type="map_builder" name="map_builder" output="$(arg output_mode)" required="true">
    <param name="settings" value="$(arg settings)"/>
    <param name="output" value="$(arg output)"/>
    <param name="encoder" value="$(arg encoder)"/>
    <param name="encoder_model" value="$(arg encoder_model)"/>
  </node>

  <node if="$(eval bag != '')" pkg="rosbag" type="play" name="mapping_bag_play"
        args="--clock -q -d 1 -r $(arg rate) $(arg bag)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../config/mapping.rviz"/>
</launch>
