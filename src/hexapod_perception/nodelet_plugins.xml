<library path="lib/libhexapod_perception_nodelets">
  <class name="hexapod_perception/CloudFusionNodelet" type="hexapod_perception::CloudFusionNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Depth clouds + TF (tf2 MessageFilter) -> filtered -> shared bounded OctoMap.</description>
  </class>
  <class name="hexapod_perception/ElevationMapNodelet" type="hexapod_perception::ElevationMapNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Shared OctoMap -> /elevation_map (elevation + edge layers) centred on base_link, rviz views, ~clear_map.</description>
  </class>
</library>
