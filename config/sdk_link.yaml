# Link to a real Jaco2 through Kinova's communication-layer library (RS-485 pass-through), used with
# `link:=sdk`. See docs/real_arm.md. Activating RS-485 mode disables the joystick until the arm reboots.

transport: usb                # usb | ethernet (which Kinova library and which init function)
library: ""                   # path of the .so; "" = search search_dirs for Kinova's file names
                              #   usb:      Kinova.API.CommLayerUbuntu.so, USBCommLayerUbuntu.so
                              #   ethernet: Kinova.API.EthCommLayerUbuntu.so, EthCommLayerUbuntu.so
                              # a bare file name is also tried through the dynamic loader (LD_LIBRARY_PATH)
search_dirs:                  # folders tried in order when 'library' is not a path
  - /opt/JACO2SDK/API
  - /opt/kinova/API
  - /usr/local/lib/kinova
  - /usr/local/lib
  - /usr/lib

ethernet:                     # only with transport: ethernet (Kinova's defaults for a Gen2 base)
  local_ip: 192.168.100.10    # this PC's address on the arm's network
  subnet_mask: 255.255.255.0
  robot_ip: 192.168.100.11    # the arm's address (set with Kinova's Development Center)
  local_cmd_port: 25015       # [port] this PC's command port
  local_bcast_port: 25025     # [port] this PC's broadcast port
  robot_port: 55000           # [port] the arm's port
  rx_timeout_ms: 1000         # [ms] the library's receive timeout

read_delay_ms: 1.25           # [ms] wait after a burst of writes before reading the replies
poll_interval_ms: 0.5         # [ms] between reads while waiting for a reply
read_batch: 3                 # [messages] asked of each OpenRS485_Read (a USB packet holds 3)
max_reads_per_poll: 64        # [-] reads in one poll while the library keeps returning full batches
activation_settle: 0.2        # [s] after activation, wait and drop replies meant for an earlier program
