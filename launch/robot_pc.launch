<!-- Machine role "robot PC" of the two-machine lab (docs/lab_network.md): the arm link, the driver, the
     teach node (session, journal, bag and CSV export) and robot_state_publisher; no window. The master
     runs here too (roslaunch starts one when none answers at ROS_MASTER_URI).
       export ROS_MASTER_URI=http://192.168.10.1:11311      # this machine
       ./run.sh roslaunch jaco_teach robot_pc.launch ip:=192.168.10.1 participant:=P07 group:=2
       ./run.sh roslaunch jaco_teach robot_pc.launch ip:=192.168.10.1 participant:=SIM01 sim:=true
     ip: every node started here advertises this address (ROS_IP and ROS_HOSTNAME); ROS 1 itself cannot restrict the
     listening sockets to one interface (docs/lab_network.md says why and what the firewall does). -->
<launch>
  <arg name="ip" default="" doc="this machine's address on the lab network (ROS_IP of every node here); empty = the ROS_IP / ROS_HOSTNAME of the shell"/>
  <arg name="participant" doc="pseudonymous participant id (letters, digits, - and _); its journal is resumed if it exists"/>
  <arg name="group" default="2" doc="1 = preference only, 2 = preference plus all meta-modalities"/>
  <arg name="lang" default="de" doc="language journaled with the session: de | en"/>
  <arg name="n_trials" default="40" doc="evaluated pairs in the session (the paper: 40)"/>
  <arg name="sim" default="false" doc="true = the fake arm with the minigolf judge (launch/sim.launch); false = the real arm (launch/lab.launch)"/>
  <arg name="real_time" default="true" doc="sim only: pace the simulated clock at wall-clock speed (a person at the GUI); false = as fast as the CPU allows"/>
  <arg name="journal_dir" default="" doc="folder of the journals; empty = config/study.yaml (under ROS_HOME)"/>
  <arg name="learner_config" default="" doc="learner YAML (absolute path); empty = config/learner.yaml"/>
  <arg name="link" default="can" doc="real arm only: can | sdk (docs/real_arm.md)"/>
  <arg name="channel" default="can0" doc="real arm, link:=can: bus channel"/>
  <arg name="interface" default="socketcan" doc="real arm, link:=can: python-can interface"/>
  <arg name="payload" default="0.0" doc="real arm: kg of the putter at the end effector"/>

  <!-- ROS_HOSTNAME wins over ROS_IP when both are set: set both, so a stale ROS_HOSTNAME cannot win -->
  <env if="$(eval arg('ip') != '')" name="ROS_IP" value="$(arg ip)"/>
  <env if="$(eval arg('ip') != '')" name="ROS_HOSTNAME" value="$(arg ip)"/>

  <include if="$(arg sim)" file="$(find jaco_teach)/launch/sim.launch">
    <arg name="participant" value="$(arg participant)"/>
    <arg name="group" value="$(arg group)"/>
    <arg name="lang" value="$(arg lang)"/>
    <arg name="n_trials" value="$(arg n_trials)"/>
    <arg name="journal_dir" value="$(arg journal_dir)"/>
    <arg name="learner_config" value="$(arg learner_config)"/>
    <arg name="real_time" value="$(arg real_time)"/>
    <arg name="respawn_teach" value="true"/>
    <arg name="gui" value="false"/>
  </include>
  <include unless="$(arg sim)" file="$(find jaco_teach)/launch/lab.launch">
    <arg name="participant" value="$(arg participant)"/>
    <arg name="group" value="$(arg group)"/>
    <arg name="lang" value="$(arg lang)"/>
    <arg name="n_trials" value="$(arg n_trials)"/>
    <arg name="journal_dir" value="$(arg journal_dir)"/>
    <arg name="learner_config" value="$(arg learner_config)"/>
    <arg name="link" value="$(arg link)"/>
    <arg name="channel" value="$(arg channel)"/>
    <arg name="interface" value="$(arg interface)"/>
    <arg name="payload" value="$(arg payload)"/>
    <arg name="gui" value="false"/>
  </include>
</launch>
