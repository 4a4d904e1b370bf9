# UFactory xArm6 with the xArm gripper (pybullet_data/xarm/xarm6_with_gripper.urdf).
# Schema: docs/robot-profiles.md.
name: xarm6
urdf: xarm/xarm6_with_gripper.urdf
base: {xyz: [0, 0, 0], yaw_deg: 0}
arm:
  joints: [joint1, joint2, joint3, joint4, joint5, joint6]
  # Joint limits and efforts come from the URDF; the speeds are UFactory's 180 deg/s.
  velocity_limits: [3.14, 3.14, 3.14, 3.14, 3.14, 3.14]
  # Not from a datasheet: a conservative bound for the ROS path's time parameterisation.
  acceleration_limits: [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]
gripper:
  # A four-bar linkage: the drive joint moves, its five mimic joints follow through gears.
  mimic: true
  joints: [drive_joint, left_finger_joint, left_inner_knuckle_joint, right_outer_knuckle_joint,
           right_finger_joint, right_inner_knuckle_joint]
  open: [0, 0, 0, 0, 0, 0]
  # Measured between the pads: 85.9 mm at 0, touching at 0.838 rad, within 2 mm of linear
  # in between.
  closed: [0.838, 0.838, 0.838, 0.838, 0.838, 0.838]
  max_opening_m: 0.0859
  force_n: 3.0
  finger_links: [left_finger, right_finger]
tcp:
  # In the pads' flat stretch (0.13-0.17 m out from the gripper base, measured): nearer
  # the base the inner knuckles reach into the grasp, so blocks are held low in the pads.
  link: xarm_gripper_base_link
  xyz: [0, 0, 0.158]
  fingertips_m: 0.022
  approach_axis: [0, 0, 1]
  closing_axis: [0, 1, 0]
ready: [0.0, -0.4, -1.0, 0.0, 1.4, 0.0]
reach_m: 0.7
# The pads may meet; the linkage's bars touch their neighbours by design
# (found by `marcer robot check xarm6 --suggest-ignore 300`).
ignore_collisions:
  - [left_finger, right_finger]
  - [left_outer_knuckle, left_inner_knuckle]
  - [left_finger, left_inner_knuckle]
  - [right_outer_knuckle, right_inner_knuckle]
  - [right_finger, right_inner_knuckle]
  # Never in contact in 3000 random poses (`marcer robot check xarm6 --suggest-ignore
  # 3000`): not checked, as MoveIt's "Never" pairs; fewer checks, faster planning.
  - [link_base, link2]
  - [link1, link3]
  - [link3, link5]
  - [link3, link6]
  - [link4, link6]
  - [link4, left_finger]
  - [link4, left_inner_knuckle]
  - [link4, right_finger]
  - [link4, right_inner_knuckle]
  - [link5, xarm_gripper_base_link]
  - [link5, left_outer_knuckle]
  - [link5, left_finger]
  - [link5, left_inner_knuckle]
  - [link5, right_outer_knuckle]
  - [link5, right_finger]
  - [link5, right_inner_knuckle]
  - [link6, left_outer_knuckle]
  - [link6, left_finger]
  - [link6, left_inner_knuckle]
  - [link6, right_outer_knuckle]
  - [link6, right_finger]
  - [link6, right_inner_knuckle]
  - [xarm_gripper_base_link, left_finger]
  - [xarm_gripper_base_link, right_finger]
  - [left_outer_knuckle, right_outer_knuckle]
  - [left_outer_knuckle, right_finger]
  - [left_outer_knuckle, right_inner_knuckle]
  - [left_finger, right_outer_knuckle]
  - [left_finger, right_inner_knuckle]
  - [left_inner_knuckle, right_outer_knuckle]
  - [left_inner_knuckle, right_finger]
  - [left_inner_knuckle, right_inner_knuckle]
