<launch>
  <!-- hexapod_perception: CloudFusionNodelet + ElevationMapNodelet in one manager (they share the
       OctoMap in-process). args: manager (load into an existing manager; default: own manager),
       use_sim_time. -->
  <arg name="manager" default="" />
  <arg name="use_sim_time" default="true" />
  <arg name="config" default="$(find hexapod_perception)/config/perception.yaml" />
  <param name="/use_sim_time" value="$(arg use_sim_time)" />

  <arg name="own_manager" value="$(eval manager == '')" />
  <arg name="mgr" value="$(eval 'hexapod_perception_manager' if manager == '' else manager)" />

  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="hexapod_perception_manager" args="manager"
        output="screen">
    <param name="num_worker_threads" value="4" />
  </node>

  <node pkg="nodelet" type="nodelet" name="perception_fusion"
        args="load hexapod_perception/CloudFusionNodelet $(arg mgr)" output="screen">
    <rosparam command="load" file="$(arg config)" />
  </node>

  <node pkg="nodelet" type="nodelet" name="elevation_map"
        args="load hexapod_perception/ElevationMapNodelet $(arg mgr)" output="screen">
    <rosparam command="load" file="$(arg config)" />
  </node>
</launch>
