<launch>
  <!-- The participant window and the experimenter panel, clients of a running teach node.
       Include it from study.launch / sim.launch, or start it on the participant's PC:
         roslaunch jaco_teach gui.launch group:=2 lang:=de
       Needs a display (DISPLAY or a Wayland session); for screenshots without one use
       scripts/gui_screenshots. -->
  <arg name="group" default="0"
       doc="1 = preference only, 2 = all meta-modalities; 0 = take the group from the teach node's state" />
  <arg name="lang" default="de" doc="de (the study's language) or en" />
  <arg name="ns" default="/teach" doc="namespace of the teach node's services and state topic" />
  <arg name="participant_window" default="true" doc="open the participant window" />
  <arg name="experimenter" default="true" doc="open the experimenter panel" />
  <arg name="timeout" default="10.0" doc="seconds a GUI call waits for a teach-node service" />
  <arg name="participant_screen" default="-1" doc="screen number (0, 1, ...) of the participant window; -1 = the primary" />
  <arg name="experimenter_screen" default="-1" doc="screen number of the experimenter panel; -1 = the primary" />
  <arg name="fullscreen" default="false" doc="true = the participant window full screen (kiosk) on its screen" />

  <node if="$(arg participant_window)" pkg="jaco_teach" type="participant_gui" name="participant_gui"
        output="screen" required="false">
    <param name="group" value="$(arg group)" />
    <param name="lang" value="$(arg lang)" />
    <param name="ns" value="$(arg ns)" />
    <param name="timeout" value="$(arg timeout)" />
    <param name="screen" value="$(arg participant_screen)" />
    <param name="fullscreen" value="$(arg fullscreen)" />
  </node>

  <node if="$(arg experimenter)" pkg="jaco_teach" type="experimenter_panel" name="experimenter_panel"
        output="screen" required="false">
    <param name="lang" value="$(arg lang)" />
    <param name="ns" value="$(arg ns)" />
    <param name="timeout" value="$(arg timeout)" />
    <param name="screen" value="$(arg experimenter_screen)" />
  </node>
</launch>
