<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hand_grasp</name>
  <version>0.1.0</version>
  <description>Simulator and live grasp-stability monitor of the three-finger under-actuated hand with
    spatial fingers of Hamon, Chablat and Plestan (DETC2021).</description>
  <maintainer email="hand-grasp@example.com">hand_grasp developers</maintainer>
  <license>Apache-2.0</license>

  <!-- Every module hand_grasp/ imports is declared here (test/test_package_xml.py checks it). -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>hand_grasp_msgs</exec_depend>
  <!-- hand_sim serves control_msgs/action/GripperCommand on gripper_cmd where it is installed (MoveIt's
       gripper handle); not on the package index here, so the node runs without it -->
  <exec_depend>control_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- design studies (design_study): Dask's distributed scheduler, scipy's samplers and optimiser,
       tqdm's progress bar (Ubuntu noble packages python3-dask, python3-distributed, python3-scipy,
       python3-tqdm) -->
  <exec_depend>python3-dask</exec_depend>
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <!-- rosdep pip rules (no apt package; see requirements-pip.txt): rosbags, and mcap-ros2-support,
       which brings the mcap package (mcap has no rosdep key of its own); MuJoCo (physics_check,
       hand_sim's engine:=mujoco) -->
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>mcap-ros2-support</exec_depend>
  <exec_depend>python3-mujoco-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>lifecycle_msgs</test_depend>
  <test_depend>action_msgs</test_depend>
  <test_depend>python3-catkin-pkg</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <!-- a pip rule (rosdistro rosdep/python.yaml): the URDF's tests parse it with yourdfpy -->
  <test_depend>python3-yourdfpy-pip</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
