<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypelayout="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rotor_rig</name>
  <version>0.1.0</version>
  <description>
    Emulator of a rotor-bearing test rig (Torsvik and Pedersen, J. Sound Vib. 2020):
    flexible rotor, ball bearings with an inner-race spall and a flexible outer ring,
    published as ROS 2 sensor topics for condition-monitoring development.
  </description>
  <maintainer email="rotor_rig@example.com">rotor_rig developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numba</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
