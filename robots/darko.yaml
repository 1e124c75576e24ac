# DARKO's parameters for godhs-bt: base, arm, camera, LiDAR, physics and tick rates.
# Every entry is checked when the file is loaded (godhs_bt.robots.config.load_robot_config): a missing
# entry, a wrong type or a value out of range is rejected with its name and the valid range.
urdf: darko.urdf

base:
  joints: {x: base_x, y: base_y, yaw: base_yaw}
  footprint_m: [0.76, 0.665]          # RB-KAIROS length x width
  max_speed_mps: 1.0                  # translational speed limit
  max_accel_mps2: 1.0
  max_yaw_rate_radps: 1.5
  max_yaw_accel_radps2: 2.0
  position_tolerance_m: 0.03          # arrival tolerance of MoveBase
  yaw_tolerance_rad: 0.03

arm:
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  # Franka Emika Panda joint speed limits (datasheet), rad/s
  max_joint_speed_radps: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
  speed_scale: 0.5                    # fraction of the limits used by trajectories
  home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  joint_tolerance_rad: 0.01
  end_effector_frame: panda_hand

camera:
  frame: camera_optical_frame
  width_px: 320
  height_px: 240
  fov: d435_depth                     # one of the named fields of view below
  fovs_deg:                           # horizontal x vertical
    d435_depth: [87.0, 58.0]          # Intel RealSense D435 depth, per its datasheet
    godhs: [60.0, 33.75]              # the field of view used by the GODHS code
  near_m: 0.105                       # D435 minimum depth at its default resolution
  far_m: 10.0

lidar:
  frame: lidar_link
  beams: 720                          # horizontal beams per scan
  channels: 1                         # vertical channels (1: a planar scan at the LiDAR's height)
  horizontal_fov_deg: 360.0
  vertical_fov_deg: 45.0              # Ouster OS1
  min_range_m: 0.3
  max_range_m: 30.0
  noise_std_m: 0.01
  rate_hz: 10.0

sim:
  # 120 Hz: motors drive the base and the arm (velocity and position control), not forces, and at
  # 240 Hz (pybullet's default) a furnished home cost twice the wall time for motions the tests
  # cannot tell apart.
  physics_step_s: 0.008333333333333333
  tick_period_s: 0.1                     # 10 Hz behaviour-tree ticks
