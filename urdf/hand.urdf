<?xml version="1.0"?>
<robot name="hand_grasp_hand">
  <link name="hand">
    <visual>
      <origin xyz="0.0 0.0 -0.004" />
      <geometry>
        <cylinder radius="0.05" length="0.008" />
      </geometry>
    </visual>
  </link>
  <link name="finger_1_proximal_base">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.030881484822726697" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="0.014743376985427112 0.0 0.015250000000000001" rpy="0.7685086067031609 -0.0 1.5707963267948966" />
      <geometry>
        <cylinder radius="0.002" length="0.04242309111483612" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_1_theta1" type="revolute">
    <origin xyz="-0.035 0.0 0.0" rpy="0.0 -0.8022877200917357 0.0" />
    <parent link="hand" />
    <child link="finger_1_proximal_base" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="0.40228772009173563" upper="2.0022877200917355" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_1_O1" />
  <joint name="finger_1_O1_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_proximal_base" />
    <child link="finger_1_O1" />
  </joint>
  <link name="finger_1_P1" />
  <joint name="finger_1_P1_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_proximal_base" />
    <child link="finger_1_P1" />
  </joint>
  <link name="finger_1_C" />
  <joint name="finger_1_C_fixed" type="fixed">
    <origin xyz="0.029486753970854224 0.0 0.030500000000000003" />
    <parent link="finger_1_proximal_base" />
    <child link="finger_1_C" />
  </joint>
  <link name="finger_1_alpha_a">
    <visual>
      <origin xyz="-0.029486753970854224 0.015440742411363353 3.469446951953614e-18" rpy="3.141592653589793 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0.029486753970854224 0.015440742411363353 3.469446951953614e-18" rpy="3.141592653589793 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_1_theta2" type="revolute">
    <origin xyz="0.029486753970854224 0.0 0.030500000000000003" rpy="0.8410942177982581 -1.1453733777304689 0.9639399062511042" />
    <parent link="finger_1_proximal_base" />
    <child link="finger_1_alpha_a" />
    <axis xyz="0.6531463028551245 -0.3420201433256687 0.6755902076156604" />
    <limit lower="-2.5108283394740387" upper="-1.310828339474039" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_1_O2" />
  <joint name="finger_1_O2_fixed" type="fixed">
    <origin xyz="-0.029486753970854224 0.015440742411363348 -0.030500000000000003" />
    <parent link="finger_1_alpha_a" />
    <child link="finger_1_O2" />
  </joint>
  <link name="finger_1_O3" />
  <joint name="finger_1_O3_fixed" type="fixed">
    <origin xyz="-0.029486753970854224 0.015440742411363357 0.030500000000000003" />
    <parent link="finger_1_alpha_a" />
    <child link="finger_1_O3" />
  </joint>
  <link name="finger_1_S1" />
  <joint name="finger_1_S1_fixed" type="fixed">
    <origin xyz="-0.029486753970854224 0.015440742411363352 0.0" rpy="3.141592653589793 -1.5707963267948966 0.0" />
    <parent link="finger_1_alpha_a" />
    <child link="finger_1_S1" />
  </joint>
  <link name="finger_1_S1_face" />
  <joint name="finger_1_S1_face_fixed" type="fixed">
    <origin xyz="-0.025486753970854224 0.015440742411363353 3.469446951953614e-18" rpy="3.141592653589793 -1.5707963267948966 0.0" />
    <parent link="finger_1_alpha_a" />
    <child link="finger_1_S1_face" />
  </joint>
  <link name="finger_1_coupler">
    <visual>
      <origin xyz="-0.029486753970854228 2.6020852139652106e-18 0.030500000000000003" rpy="1.5707963267948963 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.030881484822726707" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_1_coupler" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_alpha_a" />
    <child link="finger_1_coupler" />
    <axis xyz="-0.6531463028551245 0.3420201433256689 0.6755902076156604" />
  </joint>
  <link name="finger_1_O4" />
  <joint name="finger_1_O4_fixed" type="fixed">
    <origin xyz="-0.02948675397085423 -0.015440742411363352 0.030500000000000003" />
    <parent link="finger_1_coupler" />
    <child link="finger_1_O4" />
  </joint>
  <link name="finger_1_O6" />
  <joint name="finger_1_O6_fixed" type="fixed">
    <origin xyz="-0.029486753970854224 2.506090368788403e-18 0.030500000000000003" />
    <parent link="finger_1_coupler" />
    <child link="finger_1_O6" />
  </joint>
  <link name="finger_1_alpha_b">
    <visual>
      <origin xyz="-0.029486753970854224 -0.01544074241136335 3.469446951953614e-18" rpy="-3.141592653589793 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0.029486753970854224 -0.01544074241136335 3.469446951953614e-18" rpy="-3.141592653589793 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_1_alpha_b" type="continuous">
    <origin xyz="0.029486753970854224 0.0 0.030500000000000003" />
    <parent link="finger_1_proximal_base" />
    <child link="finger_1_alpha_b" />
    <axis xyz="-0.6531463028551245 -0.3420201433256687 -0.6755902076156604" />
  </joint>
  <link name="finger_1_O5" />
  <joint name="finger_1_O5_fixed" type="fixed">
    <origin xyz="-0.029486753970854224 -0.015440742411363348 -0.030500000000000003" />
    <parent link="finger_1_alpha_b" />
    <child link="finger_1_O5" />
  </joint>
  <link name="finger_1_O4_b" />
  <joint name="finger_1_O4_b_fixed" type="fixed">
    <origin xyz="-0.02948675397085423 -0.015440742411363352 0.030500000000000003" />
    <parent link="finger_1_alpha_b" />
    <child link="finger_1_O4_b" />
  </joint>
  <link name="finger_1_S2" />
  <joint name="finger_1_S2_fixed" type="fixed">
    <origin xyz="-0.029486753970854224 -0.01544074241136335 0.0" rpy="-3.141592653589793 -1.5707963267948966 0.0" />
    <parent link="finger_1_alpha_b" />
    <child link="finger_1_S2" />
  </joint>
  <link name="finger_1_S2_face" />
  <joint name="finger_1_S2_face_fixed" type="fixed">
    <origin xyz="-0.025486753970854224 -0.01544074241136335 3.469446951953614e-18" rpy="-3.141592653589793 -1.5707963267948966 0.0" />
    <parent link="finger_1_alpha_b" />
    <child link="finger_1_S2_face" />
  </joint>
  <link name="finger_1_intermediate">
    <visual>
      <origin xyz="0.0 -2.454674370376832e-18 0.02050000000000001" rpy="3.141592653589793 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 -2.454674370376832e-18 0.02050000000000001" rpy="3.141592653589793 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_1_theta6" type="revolute">
    <origin xyz="-0.029486753970854224 2.506090368788403e-18 0.030500000000000003" rpy="3.141592653589793 0.76850860670316 3.1415926535897927" />
    <parent link="finger_1_coupler" />
    <child link="finger_1_intermediate" />
    <axis xyz="3.2460749645614047e-16 1.0000000000000004 0.0" />
    <limit lower="-2.3730840468866323" upper="-0.7730840468866322" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_1_O7" />
  <joint name="finger_1_O7_fixed" type="fixed">
    <origin xyz="0.0 -4.909348740753664e-18 0.041" />
    <parent link="finger_1_intermediate" />
    <child link="finger_1_O7" />
  </joint>
  <link name="finger_1_S3" />
  <joint name="finger_1_S3_fixed" type="fixed">
    <origin xyz="0.0 -2.454674370376832e-18 0.020499999999999997" rpy="3.141592653589793 -1.5707963267948963 0.0" />
    <parent link="finger_1_intermediate" />
    <child link="finger_1_S3" />
  </joint>
  <link name="finger_1_S3_face" />
  <joint name="finger_1_S3_face_fixed" type="fixed">
    <origin xyz="0.0040000000000000036 -3.753104356201394e-18 0.02050000000000001" rpy="3.141592653589793 -1.5707963267948963 0.0" />
    <parent link="finger_1_intermediate" />
    <child link="finger_1_S3_face" />
  </joint>
  <link name="finger_1_distal">
    <visual>
      <origin xyz="0.0 -2.2750640505931606e-18 0.019000000000000003" rpy="3.141592653589793 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 -2.2750640505931606e-18 0.019000000000000003" rpy="3.141592653589793 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="-0.008000000000000007 2.5968599716491244e-18 0.0" rpy="-3.2460749645614027e-16 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.016000000000000014" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_1_theta7" type="revolute">
    <origin xyz="0.0 -4.909348740753664e-18 0.041" rpy="-3.2460749645614047e-16 -1.570796326794896 0.0" />
    <parent link="finger_1_intermediate" />
    <child link="finger_1_distal" />
    <axis xyz="3.2460749645614047e-16 1.0000000000000004 0.0" />
    <limit lower="1.5707963267948966" upper="3.1707963267948966" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_1_P8" />
  <joint name="finger_1_P8_fixed" type="fixed">
    <origin xyz="-0.016000000000000014 5.193719943298249e-18 0.0" />
    <parent link="finger_1_distal" />
    <child link="finger_1_P8" />
  </joint>
  <link name="finger_1_S4" />
  <joint name="finger_1_S4_fixed" type="fixed">
    <origin xyz="0.0 -2.2750640505931606e-18 0.019000000000000003" rpy="3.141592653589793 -1.5707963267948966 0.0" />
    <parent link="finger_1_distal" />
    <child link="finger_1_S4" />
  </joint>
  <link name="finger_1_S4_face" />
  <joint name="finger_1_S4_face_fixed" type="fixed">
    <origin xyz="0.0040000000000000036 -3.573494036417723e-18 0.019000000000000003" rpy="3.141592653589793 -1.5707963267948966 0.0" />
    <parent link="finger_1_distal" />
    <child link="finger_1_S4_face" />
  </joint>
  <link name="finger_1_cross_p1" />
  <joint name="finger_1_psi1" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_proximal_base" />
    <child link="finger_1_cross_p1" />
    <axis xyz="0.6950637776732439 0.0 0.7189480822469724" />
  </joint>
  <link name="finger_1_lever">
    <visual>
      <origin xyz="-0.018973150049349338 8.47751247184517e-19 0.0010097411573642672" rpy="-1.5176270074925884 2.371216968113836e-18 1.5707963267948966" />
      <geometry>
        <cylinder radius="0.002" length="0.038000000000000006" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="-0.013980215825836355 6.246588137149073e-19 0.0007440198001631444" rpy="-1.5176270074925884 2.371216968113837e-18 1.5707963267948966" />
      <geometry>
        <cylinder radius="0.002" length="0.028000000000000004" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_1_psi2" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_cross_p1" />
    <child link="finger_1_lever" />
    <axis xyz="4.249518904769092e-17 1.0 -4.108344866866233e-17" />
  </joint>
  <link name="finger_1_P2" />
  <joint name="finger_1_P2_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_lever" />
    <child link="finger_1_P2" />
  </joint>
  <link name="finger_1_P3" />
  <joint name="finger_1_P3_fixed" type="fixed">
    <origin xyz="-0.037946300098698676 1.695502494369034e-18 0.0020194823147285344" />
    <parent link="finger_1_lever" />
    <child link="finger_1_P3" />
  </joint>
  <link name="finger_1_P11" />
  <joint name="finger_1_P11_fixed" type="fixed">
    <origin xyz="-0.02796043165167271 1.2493176274298147e-18 0.0014880396003262887" />
    <parent link="finger_1_lever" />
    <child link="finger_1_P11" />
  </joint>
  <link name="finger_1_cross_p6" />
  <joint name="finger_1_psi6" type="continuous">
    <origin xyz="-0.029486753970854224 2.506090368788403e-18 0.030500000000000003" />
    <parent link="finger_1_coupler" />
    <child link="finger_1_cross_p6" />
    <axis xyz="0.695063777673244 -5.907373326485344e-17 -0.7189480822469724" />
  </joint>
  <link name="finger_1_P6" />
  <joint name="finger_1_P6_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_cross_p6" />
    <child link="finger_1_P6" />
  </joint>
  <link name="finger_1_rocker">
    <visual>
      <origin xyz="-0.017734851998575045 4.735693652211759e-19 -0.006817259316517086" rpy="-1.9377816441536082 -8.943061404629201e-18 1.5707963267948966" />
      <geometry>
        <cylinder radius="0.002" length="0.03800000000000001" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_1_psi5" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_cross_p6" />
    <child link="finger_1_rocker" />
    <axis xyz="-4.249518904769092e-17 -1.0 4.108344866866233e-17" />
  </joint>
  <link name="finger_1_P5" />
  <joint name="finger_1_P5_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_rocker" />
    <child link="finger_1_P5" />
  </joint>
  <link name="finger_1_P4" />
  <joint name="finger_1_P4_fixed" type="fixed">
    <origin xyz="-0.014934612209326348 3.987952549230954e-19 -0.005740849950751227" />
    <parent link="finger_1_rocker" />
    <child link="finger_1_P4" />
  </joint>
  <link name="finger_1_P7" />
  <joint name="finger_1_P7_fixed" type="fixed">
    <origin xyz="-0.03546970399715009 9.471387304423518e-19 -0.013634518633034172" />
    <parent link="finger_1_rocker" />
    <child link="finger_1_P7" />
  </joint>
  <link name="finger_1_rod_p3p4">
    <visual>
      <origin xyz="0.011505843944686164 6.046915646712321e-19 0.02661983386726012" rpy="0.40797706678801365 1.9140058255031838e-17 1.5707963267948966" />
      <geometry>
        <cylinder radius="0.002" length="0.058" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_1_rod_p3" type="continuous">
    <origin xyz="-0.037946300098698676 1.695502494369034e-18 0.0020194823147285344" />
    <parent link="finger_1_lever" />
    <child link="finger_1_rod_p3p4" />
    <axis xyz="4.249518904769092e-17 1.0 -4.108344866866233e-17" />
  </joint>
  <link name="finger_1_P4_b" />
  <joint name="finger_1_P4_b_fixed" type="fixed">
    <origin xyz="0.02301168788937233 1.2093831293424642e-18 0.05323966773452024" />
    <parent link="finger_1_rod_p3p4" />
    <child link="finger_1_P4_b" />
  </joint>
  <link name="finger_1_cross_p7" />
  <joint name="finger_1_rod_p7a" type="continuous">
    <origin xyz="-0.03546970399715009 9.471387304423518e-19 -0.013634518633034172" />
    <parent link="finger_1_rocker" />
    <child link="finger_1_cross_p7" />
    <axis xyz="5.453337658316254e-17 1.0 -7.302730620203237e-18" />
  </joint>
  <link name="finger_1_rod_p7p8">
    <visual>
      <origin xyz="0.009734851998575038 -3.3138376394888337e-19 0.027317259316517087" rpy="0.34233185608439237 -1.0763966959661278e-17 1.5707963267948966" />
      <geometry>
        <cylinder radius="0.002" length="0.057999999999999996" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_1_rod_p7b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_cross_p7" />
    <child link="finger_1_rod_p7p8" />
    <axis xyz="-0.9419744591902445 5.382046176898871e-17 0.33568455167500133" />
  </joint>
  <link name="finger_1_P8_b" />
  <joint name="finger_1_P8_b_fixed" type="fixed">
    <origin xyz="0.019469703997150076 -6.627675278977667e-19 0.054634518633034174" />
    <parent link="finger_1_rod_p7p8" />
    <child link="finger_1_P8_b" />
  </joint>
  <link name="finger_1_cross_p9" />
  <joint name="finger_1_actuator_p9a" type="continuous">
    <origin xyz="-0.03162273100668014 0.0 -0.09994295399950295" />
    <parent link="hand" />
    <child link="finger_1_cross_p9" />
    <axis xyz="3.473798298161853e-18 1.0 -1.1243671542451043e-17" />
  </joint>
  <link name="finger_1_actuator_cylinder">
    <visual>
      <origin xyz="-0.011751637741872215 4.684941102861805e-19 0.03803662259993597" rpy="-0.2996528004559286 1.124367154245104e-17 1.5707963267948966" />
      <geometry>
        <cylinder radius="0.002" length="0.07962124461288345" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_1_actuator_p9b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_cross_p9" />
    <child link="finger_1_actuator_cylinder" />
    <axis xyz="-0.955439036022838 0.0 -0.2951884964624301" />
  </joint>
  <link name="finger_1_P9" />
  <joint name="finger_1_P9_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_actuator_cylinder" />
    <child link="finger_1_P9" />
  </joint>
  <link name="finger_1_actuator_piston">
    <visual>
      <origin xyz="0.010184752709622588 -4.060282289146898e-19 -0.03296507291994451" rpy="-0.2996528004559286 1.124367154245104e-17 1.5707963267948966" />
      <geometry>
        <cylinder radius="0.002" length="0.069005078664499" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_1_actuator" type="prismatic">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_actuator_cylinder" />
    <child link="finger_1_actuator_piston" />
    <axis xyz="-0.2951884964624301 1.1768067996524986e-17 0.955439036022838" />
    <limit lower="0.08997738601864896" upper="0.12899999106867" effort="20.0" velocity="10.0" />
  </joint>
  <link name="finger_1_P11_b" />
  <joint name="finger_1_P11_b_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_1_actuator_piston" />
    <child link="finger_1_P11_b" />
  </joint>
  <link name="finger_2_proximal_base">
    <visual>
      <origin xyz="-3.469446951953614e-18 -1.734723475976807e-18 0.0" rpy="-1.260671583803486 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.030881484822726697" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="-0.014040051684072888 -0.004499345912794873 0.015250000000000001" rpy="-0.7555925212063304 -0.1566932118806374 1.7167675742357484" />
      <geometry>
        <cylinder radius="0.002" length="0.04242309111483612" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_theta1" type="revolute">
    <origin xyz="0.035 0.025 0.0" rpy="-0.30576492393722077 0.7541248090232133 -0.12188727364892328" />
    <parent link="hand" />
    <child link="finger_2_proximal_base" />
    <axis xyz="0.30517743100798334 -0.9522955085494038 0.0" />
    <limit lower="0.40228772009173563" upper="2.0022877200917355" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_2_O1" />
  <joint name="finger_2_O1_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_O1" />
  </joint>
  <link name="finger_2_P1" />
  <joint name="finger_2_P1_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_P1" />
  </joint>
  <link name="finger_2_C" />
  <joint name="finger_2_C_fixed" type="fixed">
    <origin xyz="-0.028080103368145776 -0.008998691825589746 0.030500000000000003" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_C" />
  </joint>
  <link name="finger_2_alpha_a">
    <visual>
      <origin xyz="0.03279226947010165 -0.0057054578214198685 3.469446951953614e-18" rpy="0.31012474299141046 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.03279226947010165 -0.0057054578214198685 3.469446951953614e-18" rpy="0.31012474299141046 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_2_theta2" type="revolute">
    <origin xyz="-0.028080103368145776 -0.008998691825589746 0.030500000000000003" rpy="-1.1217290012316332 0.8843974725501463 0.9472624246512602" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_alpha_a" />
    <axis xyz="-0.7263651193276935 0.1263787355447685 0.6755902076156604" />
    <limit lower="-2.5108283394740387" upper="-1.310828339474039" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_2_O2" />
  <joint name="finger_2_O2_fixed" type="fixed">
    <origin xyz="0.03279226947010165 -0.005705457821419863 -0.030500000000000003" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_O2" />
  </joint>
  <link name="finger_2_O3" />
  <joint name="finger_2_O3_fixed" type="fixed">
    <origin xyz="0.03279226947010165 -0.005705457821419874 0.030500000000000003" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_O3" />
  </joint>
  <link name="finger_2_S1" />
  <joint name="finger_2_S1_fixed" type="fixed">
    <origin xyz="0.03279226947010165 -0.005705457821419867 0.0" rpy="0.31012474299141046 -1.5707963267948966 0.0" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_S1" />
  </joint>
  <link name="finger_2_S1_face" />
  <joint name="finger_2_S1_face_fixed" type="fixed">
    <origin xyz="0.028983087435904036 -0.006926167545451802 3.469446951953614e-18" rpy="0.31012474299141046 -1.5707963267948966 0.0" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_S1_face" />
  </joint>
  <link name="finger_2_coupler">
    <visual>
      <origin xyz="0.028080103368145776 0.008998691825589742 0.030500000000000003" rpy="-1.2606715838034865 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.03088148482272671" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_coupler" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_coupler" />
    <axis xyz="0.7263651193276937 -0.12637873554476867 0.6755902076156604" />
  </joint>
  <link name="finger_2_O4" />
  <joint name="finger_2_O4_fixed" type="fixed">
    <origin xyz="0.023367937266189902 0.023702841472599358 0.030500000000000003" />
    <parent link="finger_2_coupler" />
    <child link="finger_2_O4" />
  </joint>
  <link name="finger_2_O6" />
  <joint name="finger_2_O6_fixed" type="fixed">
    <origin xyz="0.028080103368145776 0.008998691825589742 0.030500000000000003" />
    <parent link="finger_2_coupler" />
    <child link="finger_2_O6" />
  </joint>
  <link name="finger_2_alpha_b">
    <visual>
      <origin xyz="0.0233679372661899 0.02370284147259935 3.469446951953614e-18" rpy="0.31012474299141063 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0233679372661899 0.02370284147259935 3.469446951953614e-18" rpy="0.31012474299141063 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_2_alpha_b" type="continuous">
    <origin xyz="-0.028080103368145776 -0.008998691825589746 0.030500000000000003" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_alpha_b" />
    <axis xyz="0.5176114619414739 0.5250297571001468 -0.6755902076156604" />
  </joint>
  <link name="finger_2_O5" />
  <joint name="finger_2_O5_fixed" type="fixed">
    <origin xyz="0.02336793726618989 0.02370284147259935 -0.030500000000000003" />
    <parent link="finger_2_alpha_b" />
    <child link="finger_2_O5" />
  </joint>
  <link name="finger_2_O4_b" />
  <joint name="finger_2_O4_b_fixed" type="fixed">
    <origin xyz="0.023367937266189902 0.023702841472599358 0.030500000000000003" />
    <parent link="finger_2_alpha_b" />
    <child link="finger_2_O4_b" />
  </joint>
  <link name="finger_2_S2" />
  <joint name="finger_2_S2_fixed" type="fixed">
    <origin xyz="0.023367937266189895 0.02370284147259935 0.0" rpy="0.31012474299141063 -1.5707963267948966 0.0" />
    <parent link="finger_2_alpha_b" />
    <child link="finger_2_S2" />
  </joint>
  <link name="finger_2_S2_face" />
  <joint name="finger_2_S2_face_fixed" type="fixed">
    <origin xyz="0.019558755231992284 0.02248213174856742 3.469446951953614e-18" rpy="0.31012474299141063 -1.5707963267948966 0.0" />
    <parent link="finger_2_alpha_b" />
    <child link="finger_2_S2_face" />
  </joint>
  <link name="finger_2_intermediate">
    <visual>
      <origin xyz="-6.938893903907228e-18 0.0 0.02050000000000001" rpy="0.31012474299141024 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-6.938893903907228e-18 0.0 0.02050000000000001" rpy="0.31012474299141024 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_2_theta6" type="revolute">
    <origin xyz="0.028080103368145776 0.008998691825589742 0.030500000000000003" rpy="2.8546933565641215 -0.723358801013878 -2.412160928416341" />
    <parent link="finger_2_coupler" />
    <child link="finger_2_intermediate" />
    <axis xyz="0.3051774310079831 -0.9522955085494044 0.0" />
    <limit lower="-2.3730840468866323" upper="-0.7730840468866322" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_2_O7" />
  <joint name="finger_2_O7_fixed" type="fixed">
    <origin xyz="0.0 3.469446951953614e-18 0.041" />
    <parent link="finger_2_intermediate" />
    <child link="finger_2_O7" />
  </joint>
  <link name="finger_2_S3" />
  <joint name="finger_2_S3_fixed" type="fixed">
    <origin xyz="0.0 3.469446951953614e-18 0.020499999999999997" rpy="0.31012474299141024 -1.5707963267948963 0.0" />
    <parent link="finger_2_intermediate" />
    <child link="finger_2_S3" />
  </joint>
  <link name="finger_2_S3_face" />
  <joint name="finger_2_S3_face_fixed" type="fixed">
    <origin xyz="-0.003809182034197625 -0.001220709724031932 0.02050000000000001" rpy="0.31012474299141024 -1.5707963267948963 0.0" />
    <parent link="finger_2_intermediate" />
    <child link="finger_2_S3_face" />
  </joint>
  <link name="finger_2_distal">
    <visual>
      <origin xyz="0.0 3.469446951953614e-18 0.019000000000000003" rpy="0.31012474299141024 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 3.469446951953614e-18 0.019000000000000003" rpy="0.31012474299141024 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0.007618364068395236 0.0024414194480638658 0.0" rpy="-2.831467910598383 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.01600000000000001" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_theta7" type="revolute">
    <origin xyz="0.0 3.469446951953614e-18 0.041" rpy="-1.5707963267948994 1.2606715838034865 -1.2606715838034892" />
    <parent link="finger_2_intermediate" />
    <child link="finger_2_distal" />
    <axis xyz="0.3051774310079831 -0.9522955085494044 0.0" />
    <limit lower="1.5707963267948966" upper="3.1707963267948966" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_2_P8" />
  <joint name="finger_2_P8_fixed" type="fixed">
    <origin xyz="0.015236728136790473 0.0048828388961277315 0.0" />
    <parent link="finger_2_distal" />
    <child link="finger_2_P8" />
  </joint>
  <link name="finger_2_S4" />
  <joint name="finger_2_S4_fixed" type="fixed">
    <origin xyz="-6.938893903907228e-18 0.0 0.019000000000000003" rpy="0.31012474299141024 -1.5707963267948966 0.0" />
    <parent link="finger_2_distal" />
    <child link="finger_2_S4" />
  </joint>
  <link name="finger_2_S4_face" />
  <joint name="finger_2_S4_face_fixed" type="fixed">
    <origin xyz="-0.003809182034197618 -0.0012207097240319285 0.019000000000000003" rpy="0.31012474299141024 -1.5707963267948966 0.0" />
    <parent link="finger_2_distal" />
    <child link="finger_2_S4_face" />
  </joint>
  <link name="finger_2_cross_p1" />
  <joint name="finger_2_psi1" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_cross_p1" />
    <axis xyz="-0.6619061136336115 -0.21211777805702467 0.7189480822469724" />
  </joint>
  <link name="finger_2_lever">
    <visual>
      <origin xyz="0.018068045575029272 0.00579017719018942 0.0010097411573642672" rpy="3.2641777353707495e-17 -1.5176270074925884 -2.831467910598383" />
      <geometry>
        <cylinder radius="0.002" length="0.038" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="0.013313296739495252 0.004266446350665889 0.0007440198001631444" rpy="0.0 -1.5176270074925884 -2.831467910598383" />
      <geometry>
        <cylinder radius="0.002" length="0.028" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_psi2" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p1" />
    <child link="finger_2_lever" />
    <axis xyz="0.3051774310079833 -0.9522955085494038 -4.108344866866233e-17" />
  </joint>
  <link name="finger_2_P2" />
  <joint name="finger_2_P2_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_lever" />
    <child link="finger_2_P2" />
  </joint>
  <link name="finger_2_P3" />
  <joint name="finger_2_P3_fixed" type="fixed">
    <origin xyz="0.036136091150058544 0.01158035438037884 0.0020194823147285344" />
    <parent link="finger_2_lever" />
    <child link="finger_2_P3" />
  </joint>
  <link name="finger_2_P11" />
  <joint name="finger_2_P11_fixed" type="fixed">
    <origin xyz="0.026626593478990504 0.008532892701331778 0.0014880396003262887" />
    <parent link="finger_2_lever" />
    <child link="finger_2_P11" />
  </joint>
  <link name="finger_2_cross_p6" />
  <joint name="finger_2_psi6" type="continuous">
    <origin xyz="0.028080103368145776 0.008998691825589742 0.030500000000000003" />
    <parent link="finger_2_coupler" />
    <child link="finger_2_cross_p6" />
    <axis xyz="-0.6619061136336116 -0.21211777805702464 -0.7189480822469724" />
  </joint>
  <link name="finger_2_P6" />
  <joint name="finger_2_P6_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p6" />
    <child link="finger_2_P6" />
  </joint>
  <link name="finger_2_rocker">
    <visual>
      <origin xyz="0.016888819903031434 0.005412276572231927 -0.006817259316517086" rpy="1.9399864817504713 -0.10682799145045423 1.8396878850494314" />
      <geometry>
        <cylinder radius="0.002" length="0.03800000000000001" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_psi5" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p6" />
    <child link="finger_2_rocker" />
    <axis xyz="-0.3051774310079833 0.9522955085494038 4.108344866866233e-17" />
  </joint>
  <link name="finger_2_P5" />
  <joint name="finger_2_P5_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_rocker" />
    <child link="finger_2_P5" />
  </joint>
  <link name="finger_2_P4" />
  <joint name="finger_2_P4_fixed" type="fixed">
    <origin xyz="0.014222164128868578 0.004557706587142676 -0.005740849950751227" />
    <parent link="finger_2_rocker" />
    <child link="finger_2_P4" />
  </joint>
  <link name="finger_2_P7" />
  <joint name="finger_2_P7_fixed" type="fixed">
    <origin xyz="0.03377763980606287 0.010824553144463855 -0.013634518633034172" />
    <parent link="finger_2_rocker" />
    <child link="finger_2_P7" />
  </joint>
  <link name="finger_2_rod_p3p4">
    <visual>
      <origin xyz="-0.010956963510594983 -0.003511323896618084 0.02661983386726012" rpy="-0.39307988637865665 -0.11220155786313869 1.6171909249248753" />
      <geometry>
        <cylinder radius="0.002" length="0.058" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_rod_p3" type="continuous">
    <origin xyz="0.036136091150058544 0.01158035438037884 0.0020194823147285344" />
    <parent link="finger_2_lever" />
    <child link="finger_2_rod_p3p4" />
    <axis xyz="0.3051774310079833 -0.9522955085494038 -4.108344866866233e-17" />
  </joint>
  <link name="finger_2_P4_b" />
  <joint name="finger_2_P4_b_fixed" type="fixed">
    <origin xyz="-0.021913927021189966 -0.007022647793236168 0.05323966773452024" />
    <parent link="finger_2_rod_p3p4" />
    <child link="finger_2_P4_b" />
  </joint>
  <link name="finger_2_cross_p7" />
  <joint name="finger_2_rod_p7a" type="continuous">
    <origin xyz="0.03377763980606287 0.010824553144463855 -0.013634518633034172" />
    <parent link="finger_2_rocker" />
    <child link="finger_2_cross_p7" />
    <axis xyz="0.3051774310079833 -0.9522955085494038 -1.9228647580140494e-17" />
  </joint>
  <link name="finger_2_rod_p7p8">
    <visual>
      <origin xyz="-0.009270455834636197 -0.00297085712416806 0.027317259316517087" rpy="-0.3287756742030671 -0.09716220472130377 1.6038797332802188" />
      <geometry>
        <cylinder radius="0.002" length="0.058" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_rod_p7b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p7" />
    <child link="finger_2_rod_p7p8" />
    <axis xyz="0.8970380466551234 0.2874693455308132 0.33568455167500133" />
  </joint>
  <link name="finger_2_P8_b" />
  <joint name="finger_2_P8_b_fixed" type="fixed">
    <origin xyz="-0.018540911669272395 -0.00594171424833612 0.054634518633034174" />
    <parent link="finger_2_rod_p7p8" />
    <child link="finger_2_P8_b" />
  </joint>
  <link name="finger_2_cross_p9" />
  <joint name="finger_2_actuator_p9a" type="continuous">
    <origin xyz="0.03178384190649833 0.023969333724795726 -0.09994295399950295" />
    <parent link="hand" />
    <child link="finger_2_cross_p9" />
    <axis xyz="0.30517743100798334 -0.9522955085494038 -9.459239802665872e-18" />
  </joint>
  <link name="finger_2_actuator_cylinder">
    <visual>
      <origin xyz="0.011191031839684569 0.003586334616201021 0.03803662259993597" rpy="0.287248236403543 0.08652992295042555 1.5963214281393265" />
      <geometry>
        <cylinder radius="0.002" length="0.07962124461288345" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_actuator_p9b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p9" />
    <child link="finger_2_actuator_cylinder" />
    <axis xyz="0.9098603026973205 0.2915784304981937 -0.2951884964624301" />
  </joint>
  <link name="finger_2_P9" />
  <joint name="finger_2_P9_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_actuator_cylinder" />
    <child link="finger_2_P9" />
  </joint>
  <link name="finger_2_actuator_piston">
    <visual>
      <origin xyz="-0.009698894261059958 -0.0031081566673742175 -0.03296507291994451" rpy="0.2872482364035429 0.08652992295042557 1.5963214281393265" />
      <geometry>
        <cylinder radius="0.002" length="0.06900507866449898" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_actuator" type="prismatic">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_actuator_cylinder" />
    <child link="finger_2_actuator_piston" />
    <axis xyz="0.28110667935662376 0.09008486701351358 0.9554390360228379" />
    <limit lower="0.08997738601864896" upper="0.12899999106867" effort="20.0" velocity="10.0" />
  </joint>
  <link name="finger_2_P11_b" />
  <joint name="finger_2_P11_b_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_actuator_piston" />
    <child link="finger_2_P11_b" />
  </joint>
  <link name="finger_3_proximal_base">
    <visual>
      <origin xyz="-5.204170427930421e-18 1.734723475976807e-18 0.0" rpy="1.2606715838034859 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.0308814848227267" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="-0.014040051684072886 0.004499345912794876 0.015250000000000001" rpy="-0.7555925212063302 0.15669321188063753 1.4248250793540447" />
      <geometry>
        <cylinder radius="0.002" length="0.04242309111483612" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_theta1" type="revolute">
    <origin xyz="0.035 -0.025 0.0" rpy="0.30576492393722093 0.7541248090232131 0.12188727364892335" />
    <parent link="hand" />
    <child link="finger_3_proximal_base" />
    <axis xyz="-0.30517743100798356 -0.9522955085494037 -0.0" />
    <limit lower="0.40228772009173563" upper="2.0022877200917355" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_3_O1" />
  <joint name="finger_3_O1_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_O1" />
  </joint>
  <link name="finger_3_P1" />
  <joint name="finger_3_P1_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_P1" />
  </joint>
  <link name="finger_3_C" />
  <joint name="finger_3_C_fixed" type="fixed">
    <origin xyz="-0.028080103368145773 0.008998691825589752 0.030500000000000003" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_C" />
  </joint>
  <link name="finger_3_alpha_a">
    <visual>
      <origin xyz="0.03279226947010165 0.00570545782141986 3.469446951953614e-18" rpy="-0.31012474299141074 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.03279226947010165 0.00570545782141986 3.469446951953614e-18" rpy="-0.31012474299141074 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_3_theta2" type="revolute">
    <origin xyz="-0.028080103368145773 0.008998691825589752 0.030500000000000003" rpy="1.1217290012316334 0.884397472550146 -0.9472624246512604" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_alpha_a" />
    <axis xyz="0.7263651193276935 0.12637873554476833 -0.6755902076156604" />
    <limit lower="-2.5108283394740387" upper="-1.310828339474039" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_3_O2" />
  <joint name="finger_3_O2_fixed" type="fixed">
    <origin xyz="0.03279226947010165 0.005705457821419856 -0.030500000000000003" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_O2" />
  </joint>
  <link name="finger_3_O3" />
  <joint name="finger_3_O3_fixed" type="fixed">
    <origin xyz="0.03279226947010166 0.005705457821419865 0.030500000000000003" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_O3" />
  </joint>
  <link name="finger_3_S1" />
  <joint name="finger_3_S1_fixed" type="fixed">
    <origin xyz="0.03279226947010165 0.00570545782141986 0.0" rpy="-0.31012474299141074 -1.5707963267948963 0.0" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_S1" />
  </joint>
  <link name="finger_3_S1_face" />
  <joint name="finger_3_S1_face_fixed" type="fixed">
    <origin xyz="0.02898308743590404 0.0069261675454517935 3.469446951953614e-18" rpy="-0.31012474299141074 -1.5707963267948963 0.0" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_S1_face" />
  </joint>
  <link name="finger_3_coupler">
    <visual>
      <origin xyz="0.028080103368145776 -0.008998691825589746 0.030500000000000003" rpy="1.260671583803486 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.030881484822726707" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_coupler" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_coupler" />
    <axis xyz="-0.7263651193276937 -0.1263787355447685 -0.6755902076156604" />
  </joint>
  <link name="finger_3_O4" />
  <joint name="finger_3_O4_fixed" type="fixed">
    <origin xyz="0.023367937266189895 -0.023702841472599358 0.030500000000000003" />
    <parent link="finger_3_coupler" />
    <child link="finger_3_O4" />
  </joint>
  <link name="finger_3_O6" />
  <joint name="finger_3_O6_fixed" type="fixed">
    <origin xyz="0.028080103368145773 -0.008998691825589749 0.030500000000000003" />
    <parent link="finger_3_coupler" />
    <child link="finger_3_O6" />
  </joint>
  <link name="finger_3_alpha_b">
    <visual>
      <origin xyz="0.023367937266189888 -0.023702841472599358 3.469446951953614e-18" rpy="-0.31012474299141085 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.023367937266189888 -0.023702841472599358 3.469446951953614e-18" rpy="-0.31012474299141085 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_3_alpha_b" type="continuous">
    <origin xyz="-0.028080103368145773 0.008998691825589752 0.030500000000000003" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_alpha_b" />
    <axis xyz="-0.5176114619414738 0.525029757100147 0.6755902076156604" />
  </joint>
  <link name="finger_3_O5" />
  <joint name="finger_3_O5_fixed" type="fixed">
    <origin xyz="0.023367937266189884 -0.023702841472599358 -0.030500000000000003" />
    <parent link="finger_3_alpha_b" />
    <child link="finger_3_O5" />
  </joint>
  <link name="finger_3_O4_b" />
  <joint name="finger_3_O4_b_fixed" type="fixed">
    <origin xyz="0.023367937266189895 -0.023702841472599358 0.030500000000000003" />
    <parent link="finger_3_alpha_b" />
    <child link="finger_3_O4_b" />
  </joint>
  <link name="finger_3_S2" />
  <joint name="finger_3_S2_fixed" type="fixed">
    <origin xyz="0.023367937266189888 -0.023702841472599358 0.0" rpy="-0.31012474299141085 -1.5707963267948966 0.0" />
    <parent link="finger_3_alpha_b" />
    <child link="finger_3_S2" />
  </joint>
  <link name="finger_3_S2_face" />
  <joint name="finger_3_S2_face_fixed" type="fixed">
    <origin xyz="0.019558755231992273 -0.022482131748567426 3.469446951953614e-18" rpy="-0.31012474299141085 -1.5707963267948966 0.0" />
    <parent link="finger_3_alpha_b" />
    <child link="finger_3_S2_face" />
  </joint>
  <link name="finger_3_intermediate">
    <visual>
      <origin xyz="-6.938893903907228e-18 0.0 0.02050000000000001" rpy="-0.31012474299141046 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-6.938893903907228e-18 0.0 0.02050000000000001" rpy="-0.31012474299141046 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_3_theta6" type="revolute">
    <origin xyz="0.028080103368145773 -0.008998691825589749 0.030500000000000003" rpy="-2.854693356564121 -0.723358801013878 2.4121609284163408" />
    <parent link="finger_3_coupler" />
    <child link="finger_3_intermediate" />
    <axis xyz="-0.30517743100798334 -0.9522955085494043 -0.0" />
    <limit lower="-2.3730840468866323" upper="-0.7730840468866322" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_3_O7" />
  <joint name="finger_3_O7_fixed" type="fixed">
    <origin xyz="0.0 -3.469446951953614e-18 0.041" />
    <parent link="finger_3_intermediate" />
    <child link="finger_3_O7" />
  </joint>
  <link name="finger_3_S3" />
  <joint name="finger_3_S3_fixed" type="fixed">
    <origin xyz="0.0 -3.469446951953614e-18 0.020499999999999997" rpy="-0.31012474299141046 -1.5707963267948963 0.0" />
    <parent link="finger_3_intermediate" />
    <child link="finger_3_S3" />
  </joint>
  <link name="finger_3_S3_face" />
  <joint name="finger_3_S3_face_fixed" type="fixed">
    <origin xyz="-0.003809182034197625 0.0012207097240319355 0.02050000000000001" rpy="-0.31012474299141046 -1.5707963267948963 0.0" />
    <parent link="finger_3_intermediate" />
    <child link="finger_3_S3_face" />
  </joint>
  <link name="finger_3_distal">
    <visual>
      <origin xyz="0.0 -3.469446951953614e-18 0.019000000000000003" rpy="-0.31012474299141046 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 -3.469446951953614e-18 0.019000000000000003" rpy="-0.31012474299141046 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0.007618364068395236 -0.0024414194480638675 0.0" rpy="2.831467910598383 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.016000000000000014" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_theta7" type="revolute">
    <origin xyz="0.0 -3.469446951953614e-18 0.041" rpy="1.5707963267948988 1.2606715838034863 1.2606715838034888" />
    <parent link="finger_3_intermediate" />
    <child link="finger_3_distal" />
    <axis xyz="-0.30517743100798334 -0.9522955085494043 -0.0" />
    <limit lower="1.5707963267948966" upper="3.1707963267948966" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_3_P8" />
  <joint name="finger_3_P8_fixed" type="fixed">
    <origin xyz="0.015236728136790473 -0.004882838896127735 0.0" />
    <parent link="finger_3_distal" />
    <child link="finger_3_P8" />
  </joint>
  <link name="finger_3_S4" />
  <joint name="finger_3_S4_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.019000000000000003" rpy="-0.31012474299141046 -1.5707963267948966 0.0" />
    <parent link="finger_3_distal" />
    <child link="finger_3_S4" />
  </joint>
  <link name="finger_3_S4_face" />
  <joint name="finger_3_S4_face_fixed" type="fixed">
    <origin xyz="-0.003809182034197618 0.001220709724031932 0.019000000000000003" rpy="-0.31012474299141046 -1.5707963267948966 0.0" />
    <parent link="finger_3_distal" />
    <child link="finger_3_S4_face" />
  </joint>
  <link name="finger_3_cross_p1" />
  <joint name="finger_3_psi1" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_cross_p1" />
    <axis xyz="0.6619061136336115 -0.2121177780570248 -0.7189480822469724" />
  </joint>
  <link name="finger_3_lever">
    <visual>
      <origin xyz="0.018068045575029272 -0.005790177190189424 0.0010097411573642672" rpy="9.792533206112248e-17 -1.5176270074925884 2.8314679105983824" />
      <geometry>
        <cylinder radius="0.002" length="0.038" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="0.013313296739495252 -0.004266446350665892 0.0007440198001631444" rpy="3.2641777353707495e-17 -1.5176270074925884 2.8314679105983824" />
      <geometry>
        <cylinder radius="0.002" length="0.028" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_psi2" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p1" />
    <child link="finger_3_lever" />
    <axis xyz="-0.3051774310079835 -0.9522955085494037 4.108344866866233e-17" />
  </joint>
  <link name="finger_3_P2" />
  <joint name="finger_3_P2_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_lever" />
    <child link="finger_3_P2" />
  </joint>
  <link name="finger_3_P3" />
  <joint name="finger_3_P3_fixed" type="fixed">
    <origin xyz="0.036136091150058544 -0.011580354380378848 0.0020194823147285344" />
    <parent link="finger_3_lever" />
    <child link="finger_3_P3" />
  </joint>
  <link name="finger_3_P11" />
  <joint name="finger_3_P11_fixed" type="fixed">
    <origin xyz="0.026626593478990504 -0.008532892701331785 0.0014880396003262887" />
    <parent link="finger_3_lever" />
    <child link="finger_3_P11" />
  </joint>
  <link name="finger_3_cross_p6" />
  <joint name="finger_3_psi6" type="continuous">
    <origin xyz="0.028080103368145773 -0.008998691825589749 0.030500000000000003" />
    <parent link="finger_3_coupler" />
    <child link="finger_3_cross_p6" />
    <axis xyz="0.6619061136336116 -0.21211777805702478 0.7189480822469724" />
  </joint>
  <link name="finger_3_P6" />
  <joint name="finger_3_P6_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p6" />
    <child link="finger_3_P6" />
  </joint>
  <link name="finger_3_rocker">
    <visual>
      <origin xyz="0.016888819903031427 -0.005412276572231934 -0.006817259316517086" rpy="1.9399864817504715 0.10682799145045441 1.3019047685403615" />
      <geometry>
        <cylinder radius="0.002" length="0.038000000000000006" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_psi5" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p6" />
    <child link="finger_3_rocker" />
    <axis xyz="0.3051774310079835 0.9522955085494037 -4.108344866866233e-17" />
  </joint>
  <link name="finger_3_P5" />
  <joint name="finger_3_P5_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_rocker" />
    <child link="finger_3_P5" />
  </joint>
  <link name="finger_3_P4" />
  <joint name="finger_3_P4_fixed" type="fixed">
    <origin xyz="0.014222164128868571 -0.00455770658714268 -0.005740849950751227" />
    <parent link="finger_3_rocker" />
    <child link="finger_3_P4" />
  </joint>
  <link name="finger_3_P7" />
  <joint name="finger_3_P7_fixed" type="fixed">
    <origin xyz="0.033777639806062854 -0.010824553144463869 -0.013634518633034172" />
    <parent link="finger_3_rocker" />
    <child link="finger_3_P7" />
  </joint>
  <link name="finger_3_rod_p3p4">
    <visual>
      <origin xyz="-0.010956963510594987 0.0035113238966180856 0.02661983386726012" rpy="-0.39307988637865676 0.11220155786313875 1.524401728664918" />
      <geometry>
        <cylinder radius="0.002" length="0.058" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_rod_p3" type="continuous">
    <origin xyz="0.036136091150058544 -0.011580354380378848 0.0020194823147285344" />
    <parent link="finger_3_lever" />
    <child link="finger_3_rod_p3p4" />
    <axis xyz="-0.3051774310079835 -0.9522955085494037 4.108344866866233e-17" />
  </joint>
  <link name="finger_3_P4_b" />
  <joint name="finger_3_P4_b_fixed" type="fixed">
    <origin xyz="-0.021913927021189973 0.007022647793236171 0.05323966773452024" />
    <parent link="finger_3_rod_p3p4" />
    <child link="finger_3_P4_b" />
  </joint>
  <link name="finger_3_cross_p7" />
  <joint name="finger_3_rod_p7a" type="continuous">
    <origin xyz="0.033777639806062854 -0.010824553144463869 -0.013634518633034172" />
    <parent link="finger_3_rocker" />
    <child link="finger_3_cross_p7" />
    <axis xyz="0.30517743100798356 0.9522955085494038 -1.7845918051777747e-17" />
  </joint>
  <link name="finger_3_rod_p7p8">
    <visual>
      <origin xyz="-0.00927045583463619 0.002970857124168065 0.027317259316517087" rpy="-0.3287756742030668 0.09716220472130398 1.5377129203095743" />
      <geometry>
        <cylinder radius="0.002" length="0.057999999999999996" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_rod_p7b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p7" />
    <child link="finger_3_rod_p7p8" />
    <axis xyz="-0.8970380466551234 0.28746934553081344 -0.33568455167500133" />
  </joint>
  <link name="finger_3_P8_b" />
  <joint name="finger_3_P8_b_fixed" type="fixed">
    <origin xyz="-0.01854091166927238 0.00594171424833613 0.054634518633034174" />
    <parent link="finger_3_rod_p7p8" />
    <child link="finger_3_P8_b" />
  </joint>
  <link name="finger_3_cross_p9" />
  <joint name="finger_3_actuator_p9a" type="continuous">
    <origin xyz="0.03178384190649833 -0.023969333724795726 -0.09994295399950295" />
    <parent link="hand" />
    <child link="finger_3_cross_p9" />
    <axis xyz="0.30517743100798356 0.9522955085494037 -2.2177655770624774e-17" />
  </joint>
  <link name="finger_3_actuator_cylinder">
    <visual>
      <origin xyz="0.011191031839684569 -0.0035863346162010225 0.03803662259993597" rpy="0.287248236403543 -0.0865299229504256 1.5452712254504668" />
      <geometry>
        <cylinder radius="0.002" length="0.07962124461288345" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_actuator_p9b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p9" />
    <child link="finger_3_actuator_cylinder" />
    <axis xyz="-0.9098603026973204 0.29157843049819393 0.2951884964624301" />
  </joint>
  <link name="finger_3_P9" />
  <joint name="finger_3_P9_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_actuator_cylinder" />
    <child link="finger_3_P9" />
  </joint>
  <link name="finger_3_actuator_piston">
    <visual>
      <origin xyz="-0.009698894261059958 0.003108156667374219 -0.03296507291994451" rpy="0.2872482364035429 -0.08652992295042561 1.5452712254504668" />
      <geometry>
        <cylinder radius="0.002" length="0.06900507866449898" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_actuator" type="prismatic">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_actuator_cylinder" />
    <child link="finger_3_actuator_piston" />
    <axis xyz="0.28110667935662376 -0.09008486701351365 0.9554390360228379" />
    <limit lower="0.08997738601864896" upper="0.12899999106867" effort="20.0" velocity="10.0" />
  </joint>
  <link name="finger_3_P11_b" />
  <joint name="finger_3_P11_b_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_actuator_piston" />
    <child link="finger_3_P11_b" />
  </joint>
</robot>
