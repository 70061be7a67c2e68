<!-- RViz on a running session: the arm (robot_description and TF from robot_state_publisher), and the
     marker node's view of the session: table, hole and ball, the two proposed club-head paths
     (movement 1 blue, movement 2 orange, the one being shown drawn wide), the ball's path after each
     execution and the trial as text. Start it beside sim.launch, lab.launch or study.launch:
       ./run.sh roslaunch jaco_teach rviz.launch
     The marker node reads the pair's weights from the session journal, so run it on the machine
     that holds the journal. Without a display, rviz:=false starts the marker node alone. -->
<launch>
  <arg name="rviz" default="true" doc="start RViz (false: only the marker node, e.g. for a remote RViz)"/>
  <arg name="config" default="$(find jaco_teach)/config/jaco_teach.rviz" doc="RViz configuration file"/>
  <arg name="lang" default="" doc="language of the marker texts: de | en; empty = the session's"/>
  <arg name="teach_ns" default="/teach" doc="namespace of the teach node's state and outcome topics"/>
  <arg name="learner_config" default="" doc="the teach node's learner YAML (absolute path); empty = config/learner.yaml"/>
  <arg name="load_description" default="false" doc="set robot_description from urdf/j2n6s300.urdf (when no other launch file does)"/>

  <param if="$(arg load_description)" name="robot_description" textfile="$(find jaco_teach)/urdf/j2n6s300.urdf"/>

  <node name="teach_markers" pkg="jaco_teach" type="markers_node" output="screen">
    <param name="teach_ns" value="$(arg teach_ns)"/>
    <param name="lang" value="$(arg lang)"/>
    <param name="learner_config" value="$(arg learner_config)"/>
  </node>

  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(arg config)" required="false"/>
</launch>
