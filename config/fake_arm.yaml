# The fake Jaco2 (j2n6s300) behind the actuator protocol: its own body and its actuators' behaviour.
# It is a plant, not a mirror of the driver: link masses differ a few percent from the URDF the driver
# uses, and it has joint friction and sensor noise. Angles in degrees, as read off the arm.

# --- body ---
mass_scales: [1.04, 0.97, 1.03, 0.96, 1.05, 0.97]  # [-] link_1..link_6 masses (and inertias) x URDF
urdf_tensor_masses: [null, null, null, 0.1785, 0.1785, 0.727]  # [kg] mass each URDF inertia tensor was
                             # computed with (kinova-ros's quirk for wrist and hand; null = the declared
                             # mass). The plant rescales those tensors to the declared masses, so its
                             # body is consistent; the driver keeps the URDF as shipped (docs/driver.md).
dt: 0.001                    # [s] integrator substep (1 kHz)
model_rate_hz: 1000          # [Hz] evaluation rate of M(q), C(q,qd)qd, g(q); held in between
static_friction: [1.2, 1.5, 1.2, 0.6, 0.6, 0.6]    # [N m] break-away torque per joint
coulomb_friction: [0.9, 1.2, 0.9, 0.4, 0.4, 0.4]   # [N m] sliding friction
viscous_friction: [2.0, 2.5, 2.0, 0.6, 0.6, 0.6]   # [N m s/rad]
position_gain: 50.0          # [1/s] bandwidth of the actuators' position loop
max_acceleration_deg: 200    # [deg/s^2] position-loop acceleration bound (Kinova's base figure)
initial_position_deg: [275, 175, 78, 243, 83, 75]  # [deg] pose at power-up (Kinova's home)

# --- sensors ---
noise_position_deg: 0.005    # [deg] standard deviation of reported position
noise_velocity_deg: 0.05     # [deg/s] of reported speed
noise_torque: 0.05           # [N m] of reported torque
seed: 0                      # noise and fault-injection random stream

# --- actuator firmware ---
watchdog_timeout: 0.2        # [s] no torque command this long -> back to position mode
zero_torque_threshold: 0.5   # [N m] |torque| of the 0x200 sensor check that counts as zero
zero_check_validity: 1.0     # [s] a switch to torque mode must follow the check within this
switch_max_speed_deg: 5.0    # [deg/s] torque mode is refused while the joint moves faster
reply_all_values: true       # answer 0x14 / 0x200 with 0x15, 0x16 and 0x17 as the actuators do
temperature: 35.0            # [deg C] reported in 0x16
