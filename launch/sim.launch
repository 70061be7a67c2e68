<!-- Simulation: fake arm + driver, the teach node judging every movement with the minigolf model,
     robot_state_publisher. With arm:=sim (default) the fake arm and the driver run inside the teach
     node on the simulation rig's in-process CAN bus (kinova/sim.py; it does not cross processes),
     speaking the real protocol bytes, and the teach node publishes /joint_states; with arm:=driver the driver node
     (launch/driver.launch) runs them in its own process and the teach node commands it over ROS.
     Time: the fake arm and the driver run in lockstep on one simulated clock, published on /clock by
     whichever node owns it (use_sim_time is set for every node): as fast as the CPU allows by default,
     at wall-clock speed with real_time:=true (a person at the GUI).
     Example:
       ./run.sh roslaunch jaco_teach sim.launch participant:=SIM01 group:=2 -->
<launch>
  <arg name="participant" default="SIM01" doc="pseudonymous participant id (letters, digits, - and _); its journal is resumed if it exists"/>
  <arg name="group" default="2" doc="1 = preference only, 2 = preference plus all meta-modalities"/>
  <arg name="lang" default="de" doc="GUI language journaled with the session: de | en"/>
  <arg name="n_trials" default="40" doc="evaluated pairs in the session (the paper: 40)"/>
  <arg name="seed" default="-1" doc="learner seed; -1 = derived from the participant id"/>
  <arg name="journal_dir" default="" doc="folder of the journals; empty = config/study.yaml (under ROS_HOME)"/>
  <arg name="arm" default="sim" doc="sim = fake arm + driver inside the teach node (tracking check widened to config/study.yaml sim_tracking_tolerance_deg); driver = the driver node (launch/driver.launch) on the fake arm, with the driver's own 5 deg tracking check; kinematic = ideal in-process arm, no driver (quick runs)"/>
  <arg name="participant_screen" default="-1" doc="screen number (0, 1, ...) of the participant window; -1 = the primary"/>
  <arg name="experimenter_screen" default="-1" doc="screen number of the experimenter panel; -1 = the primary"/>
  <arg name="fullscreen" default="false" doc="true = the participant window full screen (kiosk) on its screen"/>
  <arg name="gui" default="false" doc="also open the participant window and experimenter panel (needs a display)"/>
  <arg name="kinematic_time_scale" default="1.0" doc="kinematic arm only: wall seconds per movement second (0 = instant)"/>
  <arg name="learner" default="real" doc="real = PIBB^2 learner; fake = toy learner (tests of the node only)"/>
  <arg name="learner_config" default="" doc="learner YAML (absolute path); empty = config/learner.yaml; this package's config/learner_paper.yaml = the paper's learner as literally described"/>
  <arg name="respawn_teach" default="false" doc="restart the teach node when it dies (it resumes from its journal)"/>
  <arg name="respawn_driver" default="false" doc="arm:=driver only: restart the driver node when it dies"/>
  <arg name="export_on_finish" default="true" doc="write the bag and CSV beside the journal when the session ends"/>
  <arg name="rviz" default="false" doc="also open RViz with the session's markers (needs a display)"/>
  <arg name="real_time" default="$(arg gui)" doc="pace the simulated clock at wall-clock speed (default: with the GUI); false = as fast as the CPU allows"/>

  <param name="robot_description" textfile="$(find jaco_teach)/urdf/j2n6s300.urdf"/>
  <!-- the fake arm's simulated clock drives /clock; the kinematic arm has none -->
  <param name="use_sim_time" value="$(eval arg('arm') != 'kinematic')"/>

  <group if="$(eval arg('arm') == 'driver')">
    <include file="$(find jaco_teach)/launch/driver.launch">
      <arg name="link" value="fake"/>
      <arg name="real_time" value="$(arg real_time)"/>
      <arg name="respawn" value="$(arg respawn_driver)"/>
    </include>
  </group>
  <node if="$(eval arg('arm') == 'sim')" name="robot_state_publisher" pkg="robot_state_publisher"
        type="robot_state_publisher"/>

  <node name="teach" pkg="jaco_teach" type="teach_node" output="screen" required="false"
        respawn="$(arg respawn_teach)" respawn_delay="1">
    <param name="participant" value="$(arg participant)"/>
    <param name="group" value="$(arg group)"/>
    <param name="lang" value="$(arg lang)"/>
    <param name="n_trials" value="$(arg n_trials)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="learner_config" value="$(arg learner_config)"/>
    <param name="journal_dir" value="$(arg journal_dir)"/>
    <param name="arm" value="$(arg arm)"/>
    <param name="kinematic_time_scale" value="$(arg kinematic_time_scale)"/>
    <param name="real_time" value="$(arg real_time)"/>
    <param name="learner" value="$(arg learner)"/>
    <param name="judge" value="sim"/>
    <param name="export_on_finish" value="$(arg export_on_finish)"/>
    <param name="driver_ns" value="/driver"/>
  </node>

  <include if="$(arg rviz)" file="$(find jaco_teach)/launch/rviz.launch">
    <arg name="lang" value="$(arg lang)"/>
    <arg name="learner_config" value="$(arg learner_config)"/>
  </include>

  <include if="$(arg gui)" file="$(find jaco_teach)/launch/gui.launch">
    <arg name="group" value="$(arg group)"/>
    <arg name="lang" value="$(arg lang)"/>
    <arg name="participant_screen" value="$(arg participant_screen)"/>
    <arg name="experimenter_screen" value="$(arg experimenter_screen)"/>
    <arg name="fullscreen" value="$(arg fullscreen)"/>
  </include>
</launch>
