<!-- The foothold planner nodelet (hexapod_planner/FootholdPlannerNodelet) with config/planner.yaml.
     Subscribes /elevation_map, /foothold_request; publishes /foothold_plan, /planner/costmap, /planner/footholds.
     args: manager      nodelet manager to load into; empty (default): start our own "hexapod_planner_manager"
           use_sim_time default true -->
<launch>
  <arg name="manager" default=""/>
  <arg name="use_sim_time" default="true"/>
  <arg name="config" default="$(find hexapod_planner)/config/planner.yaml"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <!-- $(eval) must be a whole attribute value -->
  <arg name="own_manager" value="$(eval manager == '')"/>
  <arg name="manager_name" value="$(eval 'hexapod_planner_manager' if manager == '' else manager)"/>

  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="hexapod_planner_manager" args="manager"
        output="screen"/>
  <node pkg="nodelet" type="nodelet" name="foothold_planner" output="screen"
        args="load hexapod_planner/FootholdPlannerNodelet $(arg manager_name)">
    <rosparam command="load" file="$(arg config)"/>
  </node>
</launch>
