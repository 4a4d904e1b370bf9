# KUKA LBR iiwa 14 (pybullet_data/kuka_iiwa) with a Schunk WSG50 gripper: kuka_iiwa_wsg50.urdf
# beside this file combines the two. Schema: docs/robot-profiles.md.
name: kuka_iiwa
urdf: kuka_iiwa_wsg50.urdf
# Set 12 cm back: the tall arm cannot point its hand down at table points nearer than ~0.45 m.
base: {xyz: [-0.12, 0, 0], yaw_deg: 0}
arm:
  joints: [lbr_iiwa_joint_1, lbr_iiwa_joint_2, lbr_iiwa_joint_3, lbr_iiwa_joint_4,
           lbr_iiwa_joint_5, lbr_iiwa_joint_6, lbr_iiwa_joint_7]
  # KUKA's LBR iiwa 14 R820 axis speeds (the URDF says 10 rad/s for all).
  velocity_limits: [1.71, 1.71, 1.75, 2.27, 2.44, 3.14, 3.14]
  # Not from a datasheet: a conservative bound for the ROS path's time parameterisation.
  acceleration_limits: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
gripper:
  joints: [wsg50_left_finger_joint, wsg50_right_finger_joint]
  open: [0.045, 0.045]
  closed: [0.0, 0.0]
  max_opening_m: 0.09
  force_n: 40.0
  finger_links: [wsg50_left_finger, wsg50_right_finger]
tcp:
  # 12 mm above the fingertips; the WSG50's fingers slide along its body's x axis.
  link: wsg50_base_link
  xyz: [0, 0, 0.1185]
  approach_axis: [0, 0, 1]
  closing_axis: [1, 0, 0]
ready: [0.0, 0.5, 0.0, -1.6, 0.0, 1.0, 0.0]
ik_seeds:
  - [0.0, 0.9, 0.0, -1.0, 0.0, 1.2, 0.0]
# Measured from the world origin (the scene's frame), not from the base.
reach_m: 0.75
ignore_collisions:
  - [wsg50_left_finger, wsg50_right_finger]
  # Never in contact in 3000 random poses (`marcer robot check kuka_iiwa --suggest-ignore
  # 3000`): not checked, as MoveIt's "Never" pairs; fewer checks, faster planning.
  - [lbr_iiwa_link_0, lbr_iiwa_link_2]
  - [lbr_iiwa_link_0, lbr_iiwa_link_3]
  - [lbr_iiwa_link_0, lbr_iiwa_link_4]
  - [lbr_iiwa_link_1, lbr_iiwa_link_3]
  - [lbr_iiwa_link_1, lbr_iiwa_link_4]
  - [lbr_iiwa_link_1, lbr_iiwa_link_5]
  - [lbr_iiwa_link_1, lbr_iiwa_link_6]
  - [lbr_iiwa_link_1, lbr_iiwa_link_7]
  - [lbr_iiwa_link_1, wsg50_base_link]
  - [lbr_iiwa_link_1, wsg50_left_finger]
  - [lbr_iiwa_link_2, lbr_iiwa_link_4]
  - [lbr_iiwa_link_2, lbr_iiwa_link_5]
  - [lbr_iiwa_link_2, lbr_iiwa_link_6]
  - [lbr_iiwa_link_2, lbr_iiwa_link_7]
  - [lbr_iiwa_link_2, wsg50_base_link]
  - [lbr_iiwa_link_2, wsg50_left_finger]
  - [lbr_iiwa_link_2, wsg50_right_finger]
  - [lbr_iiwa_link_3, lbr_iiwa_link_5]
  - [lbr_iiwa_link_3, lbr_iiwa_link_6]
  - [lbr_iiwa_link_3, lbr_iiwa_link_7]
  - [lbr_iiwa_link_3, wsg50_base_link]
  - [lbr_iiwa_link_3, wsg50_left_finger]
  - [lbr_iiwa_link_3, wsg50_right_finger]
  - [lbr_iiwa_link_4, lbr_iiwa_link_6]
  - [lbr_iiwa_link_4, lbr_iiwa_link_7]
  - [lbr_iiwa_link_4, wsg50_base_link]
  - [lbr_iiwa_link_4, wsg50_left_finger]
  - [lbr_iiwa_link_4, wsg50_right_finger]
  - [lbr_iiwa_link_5, wsg50_base_link]
  - [lbr_iiwa_link_5, wsg50_left_finger]
  - [lbr_iiwa_link_5, wsg50_right_finger]
  - [lbr_iiwa_link_6, wsg50_base_link]
  - [lbr_iiwa_link_6, wsg50_left_finger]
  - [lbr_iiwa_link_6, wsg50_right_finger]
  - [lbr_iiwa_link_7, wsg50_left_finger]
  - [lbr_iiwa_link_7, wsg50_right_finger]
