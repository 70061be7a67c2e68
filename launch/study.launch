<!-- One participant's study session: the lab arm (default) or the simulation, with the GUI.
       ./run.sh roslaunch jaco_teach study.launch group:=2 participant:=P07 lang:=de
       ./run.sh roslaunch jaco_teach study.launch group:=1 participant:=P08 sim:=true
     Starting it again with the same participant resumes the session from its journal. -->
<launch>
  <arg name="group" doc="study condition: 1 = preference only (baseline GUI), 2 = preference plus guidance, correction, demonstration, exploration, speed and fallback"/>
  <arg name="participant" doc="pseudonymous participant id (letters, digits, - and _; no names); names the journal file"/>
  <arg name="lang" default="de" doc="GUI language: de (the paper's) | en"/>
  <arg name="sim" default="false" doc="true = fake arm with the minigolf judge (launch/sim.launch); false = the real arm (launch/lab.launch)"/>
  <arg name="n_trials" default="40" doc="evaluated pairs in the session (the paper: 40)"/>
  <arg name="learner_config" default="" doc="learner YAML (absolute path); empty = config/learner.yaml; this package's config/learner_paper.yaml = the paper's learner as literally described"/>
  <arg name="journal_dir" default="" doc="folder of the journals; empty = config/study.yaml (jaco_teach/journals under ROS_HOME)"/>
  <arg name="link" default="can" doc="lab only: can (python-can bus to the arm) | sdk (USB or Ethernet through Kinova's library, see docs/real_arm.md)"/>
  <arg name="sdk_config" default="" doc="lab, link:=sdk only: YAML of the library link; empty = config/sdk_link.yaml"/>
  <arg name="transport" default="" doc="lab, link:=sdk only: usb | ethernet; empty = the YAML's"/>
  <arg name="library" default="" doc="lab, link:=sdk only: path of Kinova's communication-layer .so; empty = the YAML's"/>
  <arg name="channel" default="can0" doc="lab only: CAN channel of the arm"/>
  <arg name="interface" default="socketcan" doc="lab only: python-can interface"/>
  <arg name="payload" default="0.0" doc="lab only: kg of the putter at the end effector"/>
  <arg name="participant_screen" default="-1" doc="screen number (0, 1, ...) of the participant window; -1 = the primary"/>
  <arg name="experimenter_screen" default="-1" doc="screen number of the experimenter panel; -1 = the primary"/>
  <arg name="fullscreen" default="false" doc="true = the participant window full screen (kiosk) on its screen"/>
  <arg name="gui" default="true" doc="open the participant window and the experimenter panel"/>
  <arg name="rviz" default="false" doc="also open RViz with the session's markers (launch/rviz.launch; needs a display)"/>

  <group if="$(arg sim)">
    <include file="$(find jaco_teach)/launch/sim.launch">
      <arg name="participant" value="$(arg participant)"/>
      <arg name="group" value="$(arg group)"/>
      <arg name="lang" value="$(arg lang)"/>
      <arg name="n_trials" value="$(arg n_trials)"/>
      <arg name="learner_config" value="$(arg learner_config)"/>
      <arg name="journal_dir" value="$(arg journal_dir)"/>
      <arg name="respawn_teach" value="true"/>
      <arg name="gui" value="$(arg gui)"/>
      <arg name="participant_screen" value="$(arg participant_screen)"/>
      <arg name="experimenter_screen" value="$(arg experimenter_screen)"/>
      <arg name="fullscreen" value="$(arg fullscreen)"/>
      <arg name="rviz" value="$(arg rviz)"/>
    </include>
  </group>
  <group unless="$(arg sim)">
    <include file="$(find jaco_teach)/launch/lab.launch">
      <arg name="participant" value="$(arg participant)"/>
      <arg name="group" value="$(arg group)"/>
      <arg name="lang" value="$(arg lang)"/>
      <arg name="n_trials" value="$(arg n_trials)"/>
      <arg name="learner_config" value="$(arg learner_config)"/>
      <arg name="journal_dir" value="$(arg journal_dir)"/>
      <arg name="link" value="$(arg link)"/>
      <arg name="sdk_config" value="$(arg sdk_config)"/>
      <arg name="transport" value="$(arg transport)"/>
      <arg name="library" value="$(arg library)"/>
      <arg name="channel" value="$(arg channel)"/>
      <arg name="interface" value="$(arg interface)"/>
      <arg name="payload" value="$(arg payload)"/>
      <arg name="gui" value="$(arg gui)"/>
      <arg name="participant_screen" value="$(arg participant_screen)"/>
      <arg name="experimenter_screen" value="$(arg experimenter_screen)"/>
      <arg name="fullscreen" value="$(arg fullscreen)"/>
      <arg name="rviz" value="$(arg rviz)"/>
    </include>
  </group>
</launch>
