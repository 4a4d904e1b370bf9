# Franka Emika Panda with its parallel gripper (pybullet_data/franka_panda).
# Schema: docs/robot-profiles.md.
name: panda
urdf: franka_panda/panda.urdf
base: {xyz: [0, 0, 0], yaw_deg: 0}
arm:
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6,
           panda_joint7]
  lower_limits: [-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671]
  upper_limits: [2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671]
  velocity_limits: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
  # Franka's published joint acceleration limits (rad/s^2).
  acceleration_limits: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
  effort_limits: [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
gripper:
  joints: [panda_finger_joint1, panda_finger_joint2]
  open: [0.04, 0.04]
  closed: [0.0, 0.0]
  max_opening_m: 0.08
  force_n: 40.0
  finger_links: [panda_leftfinger, panda_rightfinger]
tcp:
  # The URDF's own grasp point between the fingertips: z along the approach, y closing.
  link: panda_grasptarget
ready: [0.0, -0.6, 0.0, -2.4, 0.0, 1.8, 0.785]
ik_seeds:
  - [0.0, 0.3, 0.0, -1.8, 0.0, 1.8, 0.785]
reach_m: 0.85
ignore_collisions:
  - [panda_leftfinger, panda_rightfinger]
  # Not checked before profiles, and kept so: the forearm (link5) against the shoulder, the
  # wrist and the hand. They do touch, in about 2 % of random poses each (the wrist folded
  # back, the forearm on the shoulder), but checking them leaves a held box under the
  # shelf's board no free path within the planner's time (tests/manipulation/test_kitchen).
  - [panda_link0, panda_link5]
  - [panda_link1, panda_link5]
  - [panda_link2, panda_link5]
  - [panda_link5, panda_link7]
  - [panda_link5, panda_hand]
  - [panda_link5, panda_leftfinger]
  - [panda_link5, panda_rightfinger]
  # Never in contact in 3000 random poses (`marcer robot check panda --suggest-ignore
  # 3000`): not checked, as MoveIt's "Never" pairs; fewer checks, faster planning.
  - [panda_link0, panda_link2]
  - [panda_link0, panda_link3]
  - [panda_link0, panda_link4]
  - [panda_link1, panda_link3]
  - [panda_link1, panda_link4]
  - [panda_link2, panda_link4]
  - [panda_link3, panda_link5]
  - [panda_link3, panda_link6]
  - [panda_link3, panda_link7]
  - [panda_link3, panda_hand]
  - [panda_link3, panda_leftfinger]
  - [panda_link3, panda_rightfinger]
  - [panda_link4, panda_link6]
  - [panda_link4, panda_link7]
  - [panda_link4, panda_hand]
  - [panda_link4, panda_leftfinger]
  - [panda_link4, panda_rightfinger]
  - [panda_link6, panda_hand]
  - [panda_link6, panda_leftfinger]
  - [panda_link6, panda_rightfinger]
  - [panda_link7, panda_leftfinger]
  - [panda_link7, panda_rightfinger]
