<library path="lib/libhexapod_perception_nodelets">
  <class name="hexapod_perception/ElevationMappingNodelet" type="hexapod_perception::ElevationMappingNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Depth clouds + TF (tf2 MessageFilter) -> filtered -> bounded OctoMap owned by the nodelet ->
      /elevation_map (elevation + edge layers) centred on base_link, rviz views, ~clear_map, /diagnostics.</description>
  </class>
</library>
