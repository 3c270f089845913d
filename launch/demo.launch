<launch>
  <!-- The canny_planner demo: the planning node (launch/planner.launch), the
       robot's tf from robot_state_publisher, the joint-state player (holds a
       state, plays planned paths published by the rviz panel on
       /canny_rviz/play) and, with rviz:=true, rviz with the demo view.
       roslaunch launch/demo.launch [urdf:=FILE] [scene:=FILE] [planner:=P] [cache_dir:=D]
                                   [initial_state:=FILE] [rviz:=true] -->
  <arg name="urdf" default="$(find canny_planner)/../config/robots/default_arm.urdf"/>
  <arg name="scene" default="$(find canny_planner)/../config/scenes/default.yaml"/>
  <arg name="joints" default=""/>
  <arg name="world_frame" default=""/>
  <arg name="planner" default=""/>
  <arg name="cache_dir" default="$(env HOME)/.cache/canny_planner"/>
  <arg name="rviz" default="false"/>
  <!-- Static identity tf world -> URDF root link from the player (the node publishes it already). -->
  <arg name="world_tf" default="false"/>
  <arg name="rviz_config" default="$(find canny_rviz)/rviz/demo.rviz"/>
  <!-- The state the player holds at start ({joint: value}); for the default
       arm, the demo's start (free in the default scene), else all zeros. -->
  <arg name="initial_state" default="$(eval find('canny_planner') + '/../config/robots/default_arm.initial.yaml' if arg('urdf').endswith('/default_arm.urdf') else '')"/>
  <!-- Named states offered by the panel ({name: [values in group order]}). -->
  <arg name="named_states" default=""/>

  <include file="$(find canny_planner)/../launch/planner.launch">
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="joints" value="$(arg joints)"/>
    <arg name="world_frame" value="$(arg world_frame)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="cache_dir" value="$(arg cache_dir)"/>
  </include>

  <rosparam if="$(eval named_states != '')" command="load" file="$(arg named_states)" ns="canny_rviz/named_states"/>

  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher"/>
  <node name="joint_state_player" pkg="canny_rviz" type="joint_state_player" output="screen">
    <param name="publish_world_tf" value="$(arg world_tf)"/>
    <rosparam if="$(eval initial_state != '')" command="load" file="$(arg initial_state)" ns="initial"/>
  </node>

  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(arg rviz_config)" output="screen"/>
</launch>
