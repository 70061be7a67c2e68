<!-- The lab: the real Jaco2 on a CAN bus through the driver node, the teach node (the experimenter
     marks hits; no simulation judge), robot_state_publisher, and optionally the GUI.
       ./run.sh roslaunch jaco_teach lab.launch participant:=P07 group:=2 channel:=can0
     Usually started through launch/study.launch. -->
<launch>
  <arg name="participant" doc="pseudonymous participant id (letters, digits, - and _); its journal is resumed if it exists"/>
  <arg name="group" doc="1 = preference only, 2 = preference plus all meta-modalities"/>
  <arg name="lang" default="de" doc="GUI language: de | en"/>
  <arg name="n_trials" default="40" doc="evaluated pairs in the session (the paper: 40)"/>
  <arg name="seed" default="-1" doc="learner seed; -1 = derived from the participant id"/>
  <arg name="learner_config" default="" doc="learner YAML (absolute path); empty = config/learner.yaml; this package's config/learner_paper.yaml = the paper's learner as literally described"/>
  <arg name="journal_dir" default="" doc="folder of the journals; empty = config/study.yaml (under ROS_HOME)"/>
  <arg name="link" default="can" doc="driver link to the arm: can (python-can bus) or sdk (Kinova SDK pass-through)"/>
  <arg name="sdk_config" default="" doc="link:=sdk only: YAML of the link through Kinova's library; empty = config/sdk_link.yaml"/>
  <arg name="transport" default="" doc="link:=sdk only: usb | ethernet; empty = the YAML's"/>
  <arg name="library" default="" doc="link:=sdk only: path of Kinova's communication-layer .so; empty = the YAML's"/>
  <arg name="interface" default="socketcan" doc="python-can interface (socketcan, pcan, ...)"/>
  <arg name="channel" default="can0" doc="bus channel of the arm"/>
  <arg name="rate" default="0" doc="control rate in Hz, 1..333; 0 = config/driver.yaml (100)"/>
  <arg name="payload" default="0.0" doc="kg held at the end effector (the putter), for gravity compensation"/>
  <arg name="participant_screen" default="-1" doc="screen number (0, 1, ...) of the participant window; -1 = the primary"/>
  <arg name="experimenter_screen" default="-1" doc="screen number of the experimenter panel; -1 = the primary"/>
  <arg name="fullscreen" default="false" doc="true = the participant window full screen (kiosk) on its screen"/>
  <arg name="gui" default="true" doc="open the participant window and the experimenter panel"/>
  <arg name="export_on_finish" default="true" doc="write the bag and CSV beside the journal when the session ends"/>
  <arg name="rviz" default="false" doc="also open RViz with the session's markers (launch/rviz.launch; needs a display)"/>

  <include file="$(find jaco_teach)/launch/driver.launch">
    <arg name="link" value="$(arg link)"/>
    <arg name="sdk_config" value="$(arg sdk_config)"/>
    <arg name="transport" value="$(arg transport)"/>
    <arg name="library" value="$(arg library)"/>
    <arg name="interface" value="$(arg interface)"/>
    <arg name="channel" value="$(arg channel)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="payload" value="$(arg payload)"/>
    <arg name="required" value="true"/>
  </include>

  <node name="teach" pkg="jaco_teach" type="teach_node" output="screen" respawn="true" respawn_delay="2">
    <param name="participant" value="$(arg participant)"/>
    <param name="group" value="$(arg group)"/>
    <param name="lang" value="$(arg lang)"/>
    <param name="n_trials" value="$(arg n_trials)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="learner_config" value="$(arg learner_config)"/>
    <param name="journal_dir" value="$(arg journal_dir)"/>
    <param name="arm" value="driver"/>
    <param name="driver_ns" value="/driver"/>
    <param name="driver_timeout" value="15.0"/>
    <param name="judge" value="none"/>
    <param name="export_on_finish" value="$(arg export_on_finish)"/>
  </node>

  <include if="$(arg gui)" file="$(find jaco_teach)/launch/gui.launch">
    <arg name="group" value="$(arg group)"/>
    <arg name="lang" value="$(arg lang)"/>
    <arg name="participant_screen" value="$(arg participant_screen)"/>
    <arg name="experimenter_screen" value="$(arg experimenter_screen)"/>
    <arg name="fullscreen" value="$(arg fullscreen)"/>
  </include>
  <include if="$(arg rviz)" file="$(find jaco_teach)/launch/rviz.launch">
    <arg name="learner_config" value="$(arg learner_config)"/>
    <arg name="lang" value="$(arg lang)"/>
  </include>
</launch>
