<!-- Machine role "experimenter" (docs/lab_network.md): the experimenter panel (start, pause, stop, hit
     marks, emergency stop on Esc) and optionally RViz with the session's markers, on a laptop of its own
     or on the robot PC.
       export ROS_MASTER_URI=http://192.168.10.1:11311      # the robot PC
       ./run.sh roslaunch jaco_teach experimenter.launch ip:=192.168.10.3 rviz:=true -->
<launch>
  <arg name="ip" default="" doc="this machine's address on the lab network (ROS_IP); empty = the shell's ROS_IP / ROS_HOSTNAME"/>
  <arg name="lang" default="de" doc="de or en"/>
  <arg name="screen" default="-1" doc="screen number of the experimenter panel; -1 = the primary"/>
  <arg name="rviz" default="false" doc="also open RViz with the session's markers (launch/rviz.launch)"/>
  <arg name="timeout" default="10.0" doc="seconds a panel call waits for a teach-node service"/>

  <!-- ROS_HOSTNAME wins over ROS_IP when both are set: set both, so a stale ROS_HOSTNAME cannot win -->
  <env if="$(eval arg('ip') != '')" name="ROS_IP" value="$(arg ip)"/>
  <env if="$(eval arg('ip') != '')" name="ROS_HOSTNAME" value="$(arg ip)"/>
  <include file="$(find jaco_teach)/launch/gui.launch">
    <arg name="lang" value="$(arg lang)"/>
    <arg name="participant_window" value="false"/>
    <arg name="experimenter" value="true"/>
    <arg name="experimenter_screen" value="$(arg screen)"/>
    <arg name="timeout" value="$(arg timeout)"/>
  </include>
  <include if="$(arg rviz)" file="$(find jaco_teach)/launch/rviz.launch">
    <arg name="lang" value="$(arg lang)"/>
  </include>
</launch>
