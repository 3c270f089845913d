name: manipulator
group: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
# The wrist links sit within a few centimetres of each other by design.
allowed_collisions:
  - [wrist_1_link, wrist_3_link]
  - [forearm_link, wrist_2_link]
