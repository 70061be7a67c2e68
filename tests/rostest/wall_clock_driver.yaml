# Driver settings for the wall-clock smoke tests of the real-arm path (the SDK link against a fake arm
# in another process). The simulation's tests run on simulated time and keep config/driver.yaml; these
# run on the wall clock of a shared, possibly busy machine, where a host stall of a few hundred ms is not
# a fault of the code: the margins below are generous so that only a real failure trips them.
silent_cycles: 30             # [cycles] 300 ms without feedback (config/driver.yaml: 3)
connect_timeout: 2.0          # [s]
tracking_tolerance_deg: 15.0  # [deg] (config/driver.yaml: 5)
realtime_priority: 20         # SCHED_FIFO for the control loop thread, the lab option (refused
                              # gracefully, with a warning, where the process may not)
torque:
  handshake_timeout: 0.2      # [s] per handshake step (config/driver.yaml: 0.02)
