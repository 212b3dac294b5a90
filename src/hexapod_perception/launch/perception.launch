<launch>
  <!-- hexapod_perception: ElevationMappingNodelet (clouds + TF -> /elevation_map, rviz views, ~clear_map).
       args: manager (load into an existing manager; default: a manager of its own, i.e. a process of
       its own), standalone (true: the nodelet runs as a node of its own, no manager), use_sim_time. -->
  <arg name="manager" default="" />
  <arg name="standalone" default="false" />
  <arg name="use_sim_time" default="true" />
  <arg name="config" default="$(find hexapod_perception)/config/perception.yaml" />
  <param name="/use_sim_time" value="$(arg use_sim_time)" />

  <arg name="own_manager" value="$(eval manager == '' and not standalone)" />
  <arg name="mgr" value="$(eval 'hexapod_perception_manager' if manager == '' else manager)" />

  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="hexapod_perception_manager" args="manager"
        output="screen">
    <param name="num_worker_threads" value="4" />
  </node>

  <node pkg="nodelet" type="nodelet" name="elevation_map"
        args="$(eval 'standalone hexapod_perception/ElevationMappingNodelet' if standalone else 'load hexapod_perception/ElevationMappingNodelet ' + mgr)"
        output="screen">
    <rosparam command="load" file="$(arg config)" />
  </node>
</launch>
