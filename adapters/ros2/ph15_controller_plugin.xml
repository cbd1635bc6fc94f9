<library path="ph15_controller">
  <class name="ph15_ros2/Ph15Controller" type="ph15_ros2::Ph15Controller"
         base_class_type="controller_interface::ControllerInterface">
    <description>PHANToM 1.5A impedance control + NDOB (ph15 runtime), effort commands.</description>
  </class>
</library>
