# The 2-DOF direct-drive arm of the seed paper (Sec. V-A, Fig. 5) as tippick reads
# it (docs/arm-format.md): a parallelogram five-bar linkage, two collinear motor
# axes at the base B, no gearbox. Link a (M1, theta1) carries the end-effector pin J;
# the end-effector turns with M2 (theta2) through the parallelogram; finger 1 is at J.
#
# From the paper: the motors, their 0.5 N m torque limit, the controllers, 12-bit
# (4096 counts/rev) position sensing, the +/-20 % torque estimate, the serial link,
# and that the motor axis sat at the tipping pivot (or 5 to 35 mm off it).
# ESTIMATED, not in the paper: link_a, the joint ranges, speed and acceleration
# limits, the part masses; the IQUART module ids and baud rate are the controllers'
# usual settings. Measure your arm and replace them.
name: dd_arm
link_a: 0.05            # m, ESTIMATE: motor axis to the pin J (finger 1)
finger1_offset: [0.0, 0.0]  # m, finger 1 from J in the end-effector frame
phi_offset: 0.0         # rad: end-effector angle phi = theta2 + phi_offset
base: first_pole        # the motor axis at the first tip's pole; or [x, y] in metres
reach_tolerance: 0.001  # m: finger 1 may be this far off the circle of radius link_a
joints:
  # ESTIMATES. theta1 in [0, pi] keeps link a above the table when the axis sits on
  # it; 1 rad/s and 4 rad/s^2 are quasistatic rates, far below what the motors can do.
  theta1: {min: 0.0, max: 3.141592653589793, max_speed: 1.0, max_acceleration: 4.0}
  theta2: {min: -3.141592653589793, max: 3.141592653589793, max_speed: 1.0, max_acceleration: 4.0}
motors:
  model: iPower GBM6212H-150T
  controller: IQinetics IQ-MC-17-15-24C-H
  link: FTDI USB to serial UART
  torque_limit: 0.5          # N m per motor (paper)
  counts_per_revolution: 4096  # 12-bit position sensing (paper)
  torque_error: 0.2          # torque from current readings, +/-20 % (paper)
modules: {m1: 0, m2: 1}     # IQUART module ids of M1's and M2's controllers (0..63, distinct)
serial: {baud: 115200}      # bit/s on the FTDI link (the IQ controllers' default)
# ESTIMATES: laser-cut ABS links and 3D-printed fingers. The end-effector (plate,
# adapters, fingers, screws) about 30 g with its CoM between the fingers; link a about
# 10 g with its CoM halfway to the pin. Frame E: origin at finger 1, x towards finger 2;
# link a's frame: origin at the motor axis, x towards the pin.
end_effector: {mass: 0.030, com: [0.025, 0.0]}  # kg, m: ESTIMATE
link_a_mass: {mass: 0.010, com: [0.025, 0.0]}   # kg, m: ESTIMATE
angle_control:
  # ESTIMATES, gains the host sets on both angle controllers (in torque units): 20 N m/rad
  # holds a 0.1 N m load within 5 mrad; the controllers coast after 0.25 s without a message.
  kp: 20.0
  kd: 0.1
  timeout: 0.25
