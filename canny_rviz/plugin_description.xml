<library path="lib/libcanny_rviz_panel">
  <class name="canny_rviz/PlannerPanel"
         type="canny_rviz::PlannerPanel"
         base_class_type="rviz::Panel">
    <description>
      canny_planner: choose the planner, set start and goal, plan, build the
      roadmap (progress, cancel), read the answer and play the planned path.
    </description>
  </class>
</library>
