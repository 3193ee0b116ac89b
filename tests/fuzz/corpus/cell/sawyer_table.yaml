# AN EXAMPLE, not a measured cell: a Rethink Robotics Sawyer (the seed paper's Sec. V-C)
# in front of a table, as tippick reads it (docs/cell-format.md). Measure your cell and
# replace every number.
#
# Base frame B: Sawyer's `base` frame (x forward, y to the robot's left, z up).
# The plan's plane is vertical, faces the robot and is 0.65 m in front of the base; its
# origin is on the table top, 0.12 m below the base (a 0.75 m table beside a pedestal
# that puts the base at about 0.87 m). The plan's x (right, as the robot sees the
# table) is -y in B, its y (up) is +z, and its z (out of the plane, towards the robot)
# is -x.
#
# Tool frame T: the gripper's tip frame, z along the approach (into the plane), y along
# the jaws (from finger 1 to finger 2), its origin midway between the fingertips, on
# the plane. The gripper's jaws are not actuated (the paper's fingers are rigid).
name: sawyer_table
plane:
  origin: [0.65, 0.0, -0.12]   # m, the plan's origin in B
  x_axis: [0.0, -1.0, 0.0]     # the plan's +x in B
  y_axis: [0.0, 0.0, 1.0]      # the plan's +y (up) in B
  z_axis: [-1.0, 0.0, 0.0]     # out of the plane: x_axis cross y_axis
tool:
  at: midpoint                 # finger1, or midpoint of the fingers
  offset: [0.0, 0.0, 0.0]      # m, from that point, in the end-effector frame E
  x_axis: [0.0, 1.0, 0.0]      # T's axes in E (x from finger 1 to finger 2, z out of the plane)
  y_axis: [1.0, 0.0, 0.0]
  z_axis: [0.0, 0.0, -1.0]
