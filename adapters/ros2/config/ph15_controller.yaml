# Example controller_manager configuration (ros2_control) for the ph15 controller.
controller_manager:
  ros__parameters:
    update_rate: 1000  # Hz: the runtime's dt bounds default to 0.5..1.5 ms

    ph15_controller:
      type: ph15_ros2/Ph15Controller

ph15_controller:
  ros__parameters:
    joints: [waist, shoulder, elbow]
    # joint convention of the hardware interface relative to the paper's q
    # (q3 absolute). The PHANToM ROS (omni) driver convention: [-1, 1, 1] + relative elbow.
    joint_sign: [1.0, 1.0, 1.0]
    joint3_relative: false
    joint_offset: [0.0, 0.0, 0.0]
    use_velocity: false        # true: claim <joint>/velocity and pass it as qd
    law: 2                     # 1, 2, 3: paper eqs. 3, 5, 6
    ndob_mode: 1               # 0 off, 1 online, 2 offline, 3 auto
    stiffness: [7.5, 7.5, 7.5]                           # K diagonal [N/m] (Table I)
    damping: [5.477225575051661, 5.477225575051661, 5.477225575051661]  # [N s/m]
    setpoint: []               # [x, y, z] m: ramp to it (PH15_REF_SETPOINT); empty: x_d = 0 (home pose)
