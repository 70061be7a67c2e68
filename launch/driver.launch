<!-- Kinova Jaco2 driver (node "driver": services and topics under /driver), optionally with the fake
     arm in the same process, and robot_state_publisher on /joint_states.
       Simulation:  ./run.sh roslaunch jaco_teach driver.launch
       Lab:         ./run.sh roslaunch jaco_teach driver.launch link:=can interface:=socketcan channel:=can0 -->
<launch>
  <arg name="link" default="fake" doc="fake = fake arm in the driver's process on a python-can virtual bus; can = a python-can bus to the arm; sdk = Kinova's library (RS-485 pass-through)"/>
  <arg name="interface" default="socketcan" doc="python-can interface when link:=can (socketcan, pcan, ...)"/>
  <arg name="channel" default="" doc="bus channel; empty = jaco_sim (fake) or can0 (can)"/>
  <arg name="sdk_config" default="" doc="link:=sdk only: YAML of the library link; empty = config/sdk_link.yaml"/>
  <arg name="transport" default="" doc="link:=sdk only: usb | ethernet; empty = the YAML's"/>
  <arg name="library" default="" doc="link:=sdk only: path of Kinova's communication library; empty = the YAML's"/>
  <arg name="rate" default="0" doc="control and joint-state rate in Hz, 1..333; 0 = config/driver.yaml (100)"/>
  <arg name="driver_config" default="" doc="driver YAML; empty = config/driver.yaml"/>
  <arg name="fake_arm_config" default="" doc="fake-arm YAML; empty = config/fake_arm.yaml"/>
  <arg name="payload" default="0.0" doc="kg held at the end effector (counted in gravity compensation)"/>
  <arg name="gravity_scale" default="-1" doc="demonstration gravity compensation scale; -1 = config (1.0)"/>
  <arg name="robot_state_publisher" default="true" doc="start robot_state_publisher with urdf/j2n6s300.urdf"/>
  <arg name="required" default="false" doc="end the launch when the driver dies"/>
  <arg name="real_time" default="false" doc="link:=fake only: pace the simulated clock at wall-clock speed; false = as fast as the CPU allows"/>
  <arg name="respawn" default="false" doc="restart the driver node when it dies"/>

  <param name="robot_description" textfile="$(find jaco_teach)/urdf/j2n6s300.urdf"/>
  <!-- link:=fake: the fake arm and the driver run on a simulated clock that the driver publishes on /clock -->
  <param if="$(eval arg('link') == 'fake')" name="/use_sim_time" value="true"/>

  <node name="driver" pkg="jaco_teach" type="driver_node" output="screen" required="$(arg required)"
        respawn="$(arg respawn)" respawn_delay="1">
    <param name="real_time" value="$(arg real_time)"/>
    <param name="link" value="$(arg link)"/>
    <param name="interface" value="$(arg interface)"/>
    <param name="channel" value="$(arg channel)" if="$(eval arg('channel') != '')"/>
    <param name="channel" value="jaco_sim" if="$(eval arg('channel') == '' and arg('link') == 'fake')"/>
    <param name="channel" value="can0" if="$(eval arg('channel') == '' and arg('link') != 'fake')"/>
    <param name="config" value="$(arg sdk_config)"/>
    <param name="transport" value="$(arg transport)"/>
    <param name="library" value="$(arg library)"/>
    <param name="rate" value="$(arg rate)" type="double"/>
    <param name="driver_config" value="$(arg driver_config)"/>
    <param name="fake_arm_config" value="$(arg fake_arm_config)"/>
    <param name="payload" value="$(arg payload)" type="double"/>
    <param name="gravity_scale" value="$(arg gravity_scale)" type="double"/>
  </node>

  <node if="$(arg robot_state_publisher)" name="robot_state_publisher" pkg="robot_state_publisher"
        type="robot_state_publisher"/>
</launch>
