<!-- E2Map LLM bridge: goal_selector (instruction -> goals), reflection (event -> description
     -> emotion -> e2map_server update) and instruction (goals -> move_base, events).
       roslaunch launch/llm_bridge.launch map:=/path/to/e2map_dir backend:=offline
     Needs a running e2map_server (launch/e2map_server.launch) for map updates and a move_base
     action server (launch/navigation.launch) for the instruction node.
     Node parameters: the settings dataclasses of e2map_llm_bridge/src/e2map_llm_bridge/settings.py
     (defaults, units), overridden by config/llm_bridge.yaml (one section per node) and the
     arguments below; model settings per role: config/llm_models.yaml. Arguments left empty
     keep the node's setting. -->
<launch>
  <arg name="map" default="" doc="E2Map directory with per-cell language features (needed by the goal selector)"/>
  <arg name="backend" default="" doc="offline | openai | ollama for every role; empty: as in models_config"/>
  <arg name="models_config" default="$(dirname)/../config/llm_models.yaml" doc="model settings per role"/>
  <arg name="bridge_config" default="$(dirname)/../config/llm_bridge.yaml" doc="overrides of node parameters"/>
  <arg name="image_topic" default="" doc="camera topic; empty: the node's setting (ReflectionSettings.image_topic)"/>
  <arg name="on_event" default="" doc="resume | end; empty: the node's setting (InstructionSettings.on_event)"/>
  <arg name="journal" default="" doc="reflection journal (JSONL); empty: the node's setting (ReflectionSettings.journal)"/>
  <arg name="goal_selector" default="true" doc="start the goal_selector node"/>
  <arg name="reflection" default="true" doc="start the reflection node"/>
  <arg name="instruction" default="true" doc="start the instruction node"/>
  <arg name="output" default="screen"/>

  <!-- Sections goal_selector / reflection / instruction become the nodes' private parameters. -->
  <rosparam command="load" file="$(arg bridge_config)"/>

  <node if="$(arg goal_selector)" pkg="e2map_llm_bridge" type="goal_selector" name="goal_selector" output="$(arg output)">
    <param name="map" value="$(arg map)"/>
    <param name="models_config" value="$(arg models_config)"/>
    <param if="$(eval arg('backend') != '')" name="backend" value="$(arg backend)"/>
  </node>

  <node if="$(arg reflection)" pkg="e2map_llm_bridge" type="reflection" name="reflection" output="$(arg output)">
    <param name="models_config" value="$(arg models_config)"/>
    <param if="$(eval arg('backend') != '')" name="backend" value="$(arg backend)"/>
    <param if="$(eval arg('image_topic') != '')" name="image_topic" value="$(arg image_topic)"/>
    <param if="$(eval arg('journal') != '')" name="journal" value="$(arg journal)"/>
  </node>

  <node if="$(arg instruction)" pkg="e2map_llm_bridge" type="instruction" name="instruction" output="$(arg output)">
    <param if="$(eval arg('on_event') != '')" name="on_event" value="$(arg on_event)"/>
  </node>
</launch>
