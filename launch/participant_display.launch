<!-- Machine role "participant display" (docs/lab_network.md): the participant window only, a client of
     the teach node on the robot PC. It publishes a heartbeat; when it stops (this machine or the link
     gone) the session pauses, and when a participant window is back the same trial goes on.
       export ROS_MASTER_URI=http://192.168.10.1:11311      # the robot PC
       ./run.sh roslaunch jaco_teach participant_display.launch ip:=192.168.10.2 group:=2 fullscreen:=true -->
<launch>
  <arg name="ip" default="" doc="this machine's address on the lab network (ROS_IP); empty = the shell's ROS_IP / ROS_HOSTNAME"/>
  <arg name="group" default="0" doc="1 | 2; 0 = take the group from the teach node's state"/>
  <arg name="lang" default="de" doc="de (the study's language) or en"/>
  <arg name="screen" default="-1" doc="screen number of the participant window; -1 = the primary"/>
  <arg name="fullscreen" default="true" doc="the participant window as a kiosk on its screen"/>
  <arg name="timeout" default="10.0" doc="seconds a GUI call waits for a teach-node service"/>

  <!-- ROS_HOSTNAME wins over ROS_IP when both are set: set both, so a stale ROS_HOSTNAME cannot win -->
  <env if="$(eval arg('ip') != '')" name="ROS_IP" value="$(arg ip)"/>
  <env if="$(eval arg('ip') != '')" name="ROS_HOSTNAME" value="$(arg ip)"/>
  <include file="$(find jaco_teach)/launch/gui.launch">
    <arg name="group" value="$(arg group)"/>
    <arg name="lang" value="$(arg lang)"/>
    <arg name="participant_window" value="true"/>
    <arg name="experimenter" value="false"/>
    <arg name="participant_screen" value="$(arg screen)"/>
    <arg name="fullscreen" value="$(arg fullscreen)"/>
    <arg name="timeout" value="$(arg timeout)"/>
  </include>
</launch>
