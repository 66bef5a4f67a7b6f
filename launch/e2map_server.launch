<!-- The E2Map server on a map (E2Map directory or map_server .yaml), optionally with rviz.
     roslaunch launch/e2map_server.launch map:=config/maps/room/room.yaml rviz:=true -->
<launch>
  <arg name="map" default="$(dirname)/../config/maps/room/room.yaml"
       doc="E2Map directory or map_server .yaml to serve"/>
  <arg name="objects" default="" doc="optional objects YAML with labels_image + label_names (e.g. config/maps/room/objects.yaml)"/>
  <arg name="frame_id" default="map" doc="frame of the served grids"/>
  <arg name="autosave" default="false" doc="save the map after every accepted update"/>
  <arg name="autosave_path" default="" doc="E2Map directory for autosave (empty: the loaded E2Map directory)"/>
  <arg name="rviz" default="false" doc="start rviz with config/e2map_server.rviz"/>
  <arg name="output" default="screen"/>

  <node pkg="e2map_core_ros" type="e2map_server" name="e2map_server" output="$(arg output)" required="true">
    <rosparam command="load" file="$(dirname)/../config/e2map_server.yaml"/>
    <param name="map" value="$(arg map)"/>
    <param name="objects" value="$(arg objects)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="autosave" value="$(arg autosave)"/>
    <param name="autosave_path" value="$(arg autosave_path)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(dirname)/../config/e2map_server.rviz"/>
</launch>
