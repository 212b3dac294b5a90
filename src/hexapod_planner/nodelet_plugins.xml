<library path="lib/libhexapod_planner_nodelet">
  <class name="hexapod_planner/FootholdPlannerNodelet" type="hexapod_planner::FootholdPlannerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>NDCI costmap + bounded foothold optimisation of one tripod step (paper Eq. 1-2, 9-11):
      /elevation_map + /foothold_request -> /foothold_plan, rviz views /planner/costmap, /planner/footholds.</description>
  </class>
</library>
