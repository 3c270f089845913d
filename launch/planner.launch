<launch>
  <!-- The planning node for any robot and scene file.
       roslaunch launch/planner.launch urdf:=FILE scene:=FILE [joints:=a,b,c] [world_frame:=F]
                                       [planner:=cells|roadmap|voronoi|freeways] -->
  <arg name="urdf" default="$(find canny_planner)/../config/robots/default_arm.urdf"/>
  <arg name="scene" default="$(find canny_planner)/../config/scenes/default.yaml"/>
  <arg name="joints" default=""/>
  <arg name="world_frame" default=""/>
  <!-- Overrides default_planner of the params file when set. -->
  <arg name="planner" default=""/>
  <arg name="params" default="$(find canny_planner)/../config/planner.yaml"/>
  <arg name="cache_dir" default="$(env HOME)/.cache/canny_planner"/>

  <param name="robot_description" textfile="$(arg urdf)"/>
  <node name="canny_planner" pkg="canny_planner" type="canny_planner_node" output="screen">
    <rosparam command="load" file="$(arg params)"/>
    <param name="robot_file" value="$(arg urdf)"/>
    <param name="scene_file" value="$(arg scene)"/>
    <param name="joints" value="$(arg joints)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="cache_dir" value="$(arg cache_dir)"/>
    <param if="$(eval planner != '')" name="default_planner" value="$(arg planner)"/>
  </node>
</launch>
