<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rotor_rig</name>
  <version>0.1.0</version>
  <description>
    Emulator of a rotor-bearing test rig (Torsvik and Pedersen, J. Sound Vib. 2020):
    flexible rotor, ball bearings with an inner-race spall and a flexible outer ring,
    published as ROS 2 sensor topics for condition-monitoring development.
  </description>
  <!-- the maintainers' identity as it signs this repository's commits -->
  <maintainer email="maintainers@users.noreply.rotorrig.example">Rotorrig maintainers</maintainer>
  <license>Apache-2.0</license>
  <author email="maintainers@users.noreply.rotorrig.example">Rotorrig maintainers</author>

  <!-- ROS 2 packages the code imports -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <!-- Python libraries (rosdep keys; mcap-ros2-support is a pip key and brings mcap) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>mcap-ros2-support</exec_depend>
  <!-- foxglove-sdk has no rosdep key yet: pip install foxglove-sdk (requirements.txt pins it) -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <test_depend>python3-websockets</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
