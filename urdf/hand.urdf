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
      <origin xyz="-5.204170427930421e-18 -3.469446951953614e-18 0.0" rpy="-1.1608626945964187 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.030881484822726697" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="-0.01352184803564573 -0.005875950189996981 0.015250000000000001" rpy="-0.7452655588743795 -0.20878569504645939 1.759782803581277" />
      <geometry>
        <cylinder radius="0.002" length="0.04242309111483612" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_theta1" type="revolute">
    <origin xyz="0.035 0.0375 0.0" rpy="-0.39101651329330045 0.7199954815207286 -0.14880786448337513" />
    <parent link="hand" />
    <child link="finger_2_proximal_base" />
    <axis xyz="0.3985484598138529 -0.917147275621536 0.0" />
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
    <origin xyz="-0.02704369607129146 -0.011751900379993963 0.030500000000000003" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_C" />
  </joint>
  <link name="finger_2_alpha_a">
    <visual>
      <origin xyz="0.03319758017772276 -0.0024095344561618458 3.469446951953614e-18" rpy="0.4099336321984779 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.03319758017772276 -0.0024095344561618458 3.469446951953614e-18" rpy="0.4099336321984779 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_2_theta2" type="revolute">
    <origin xyz="-0.02704369607129146 -0.011751900379993963 0.030500000000000003" rpy="-1.1676947637566408 0.7934755262782168 0.9853563610323789" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_alpha_a" />
    <axis xyz="-0.7353429535936146 0.05337238962280215 0.6755902076156604" />
    <limit lower="-2.5108283394740387" upper="-1.310828339474039" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_2_O2" />
  <joint name="finger_2_O2_fixed" type="fixed">
    <origin xyz="0.03319758017772276 -0.0024095344561618423 -0.030500000000000003" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_O2" />
  </joint>
  <link name="finger_2_O3" />
  <joint name="finger_2_O3_fixed" type="fixed">
    <origin xyz="0.03319758017772276 -0.0024095344561618492 0.030500000000000003" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_O3" />
  </joint>
  <link name="finger_2_S1" />
  <joint name="finger_2_S1_fixed" type="fixed">
    <origin xyz="0.03319758017772276 -0.0024095344561618423 0.0" rpy="0.4099336321984779 -1.5707963267948966 0.0" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_S1" />
  </joint>
  <link name="finger_2_S1_face" />
  <joint name="finger_2_S1_face_fixed" type="fixed">
    <origin xyz="0.02952899107523661 -0.004003728295417258 3.469446951953614e-18" rpy="0.4099336321984779 -1.5707963267948966 0.0" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_S1_face" />
  </joint>
  <link name="finger_2_coupler">
    <visual>
      <origin xyz="0.02704369607129146 0.011751900379993959 0.030500000000000003" rpy="-1.160862694596419 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.030881484822726707" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_coupler" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_alpha_a" />
    <child link="finger_2_coupler" />
    <axis xyz="0.7353429535936147 -0.05337238962280226 0.6755902076156604" />
  </joint>
  <link name="finger_2_O4" />
  <joint name="finger_2_O4_fixed" type="fixed">
    <origin xyz="0.020889811964860165 0.025913335216149767 0.030500000000000003" />
    <parent link="finger_2_coupler" />
    <child link="finger_2_O4" />
  </joint>
  <link name="finger_2_O6" />
  <joint name="finger_2_O6_fixed" type="fixed">
    <origin xyz="0.02704369607129146 0.011751900379993963 0.030500000000000003" />
    <parent link="finger_2_coupler" />
    <child link="finger_2_O6" />
  </joint>
  <link name="finger_2_alpha_b">
    <visual>
      <origin xyz="0.02088981196486016 0.02591333521614976 3.469446951953614e-18" rpy="0.40993363219847806 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.02088981196486016 0.02591333521614976 3.469446951953614e-18" rpy="0.40993363219847806 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_2_alpha_b" type="continuous">
    <origin xyz="-0.02704369607129146 -0.011751900379993963 0.030500000000000003" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_alpha_b" />
    <axis xyz="0.46271975089809764 0.5739932956948466 -0.6755902076156604" />
  </joint>
  <link name="finger_2_O5" />
  <joint name="finger_2_O5_fixed" type="fixed">
    <origin xyz="0.020889811964860158 0.02591333521614976 -0.030500000000000003" />
    <parent link="finger_2_alpha_b" />
    <child link="finger_2_O5" />
  </joint>
  <link name="finger_2_O4_b" />
  <joint name="finger_2_O4_b_fixed" type="fixed">
    <origin xyz="0.020889811964860165 0.025913335216149767 0.030500000000000003" />
    <parent link="finger_2_alpha_b" />
    <child link="finger_2_O4_b" />
  </joint>
  <link name="finger_2_S2" />
  <joint name="finger_2_S2_fixed" type="fixed">
    <origin xyz="0.020889811964860158 0.025913335216149767 0.0" rpy="0.40993363219847806 -1.5707963267948966 0.0" />
    <parent link="finger_2_alpha_b" />
    <child link="finger_2_S2" />
  </joint>
  <link name="finger_2_S2_face" />
  <joint name="finger_2_S2_face_fixed" type="fixed">
    <origin xyz="0.017221222862374017 0.024319141376894345 3.469446951953614e-18" rpy="0.40993363219847806 -1.5707963267948966 0.0" />
    <parent link="finger_2_alpha_b" />
    <child link="finger_2_S2_face" />
  </joint>
  <link name="finger_2_intermediate">
    <visual>
      <origin xyz="-6.938893903907228e-18 0.0 0.02050000000000001" rpy="0.4099336321984776 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-6.938893903907228e-18 0.0 0.02050000000000001" rpy="0.4099336321984776 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_2_theta6" type="revolute">
    <origin xyz="0.02704369607129146 0.011751900379993963 0.030500000000000003" rpy="2.7738154168652422 -0.6912176918755659 -2.1879900487389965" />
    <parent link="finger_2_coupler" />
    <child link="finger_2_intermediate" />
    <axis xyz="0.3985484598138528 -0.9171472756215365 0.0" />
    <limit lower="-2.3730840468866323" upper="-0.7730840468866322" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_2_O7" />
  <joint name="finger_2_O7_fixed" type="fixed">
    <origin xyz="-6.938893903907228e-18 0.0 0.041" />
    <parent link="finger_2_intermediate" />
    <child link="finger_2_O7" />
  </joint>
  <link name="finger_2_S3" />
  <joint name="finger_2_S3_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.020499999999999997" rpy="0.4099336321984776 -1.5707963267948963 0.0" />
    <parent link="finger_2_intermediate" />
    <child link="finger_2_S3" />
  </joint>
  <link name="finger_2_S3_face" />
  <joint name="finger_2_S3_face_fixed" type="fixed">
    <origin xyz="-0.0036685891024861514 -0.001594193839255409 0.02050000000000001" rpy="0.4099336321984776 -1.5707963267948963 0.0" />
    <parent link="finger_2_intermediate" />
    <child link="finger_2_S3_face" />
  </joint>
  <link name="finger_2_distal">
    <visual>
      <origin xyz="0.0 0.0 0.019000000000000003" rpy="0.4099336321984776 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.019000000000000003" rpy="0.4099336321984776 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0.007337178204972299 0.0031883876785108213 0.0" rpy="-2.731659021391316 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.01600000000000002" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_theta7" type="revolute">
    <origin xyz="-6.938893903907228e-18 0.0 0.041" rpy="-1.5707963267948983 1.160862694596419 -1.1608626945964207" />
    <parent link="finger_2_intermediate" />
    <child link="finger_2_distal" />
    <axis xyz="0.3985484598138528 -0.9171472756215365 0.0" />
    <limit lower="1.5707963267948966" upper="3.1707963267948966" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_2_P8" />
  <joint name="finger_2_P8_fixed" type="fixed">
    <origin xyz="0.014674356409944599 0.006376775357021643 0.0" />
    <parent link="finger_2_distal" />
    <child link="finger_2_P8" />
  </joint>
  <link name="finger_2_S4" />
  <joint name="finger_2_S4_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.019000000000000003" rpy="0.4099336321984776 -1.5707963267948966 0.0" />
    <parent link="finger_2_distal" />
    <child link="finger_2_S4" />
  </joint>
  <link name="finger_2_S4_face" />
  <joint name="finger_2_S4_face_fixed" type="fixed">
    <origin xyz="-0.0036685891024861444 -0.001594193839255409 0.019000000000000003" rpy="0.4099336321984776 -1.5707963267948966 0.0" />
    <parent link="finger_2_distal" />
    <child link="finger_2_S4_face" />
  </joint>
  <link name="finger_2_cross_p1" />
  <joint name="finger_2_psi1" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_proximal_base" />
    <child link="finger_2_cross_p1" />
    <axis xyz="-0.6374758500762286 -0.27701659806406964 0.7189480822469724" />
  </joint>
  <link name="finger_2_lever">
    <visual>
      <origin xyz="0.017401172877719355 0.007561719729985306 0.0010097411573642672" rpy="-6.528355470741499e-17 -1.5176270074925884 -2.731659021391315" />
      <geometry>
        <cylinder radius="0.002" length="0.038" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="0.012821916857266892 0.00557179348525233 0.0007440198001631444" rpy="-6.528355470741499e-17 -1.5176270074925884 -2.731659021391315" />
      <geometry>
        <cylinder radius="0.002" length="0.028" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_psi2" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p1" />
    <child link="finger_2_lever" />
    <axis xyz="0.39854845981385284 -0.917147275621536 -4.108344866866233e-17" />
  </joint>
  <link name="finger_2_P2" />
  <joint name="finger_2_P2_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_lever" />
    <child link="finger_2_P2" />
  </joint>
  <link name="finger_2_P3" />
  <joint name="finger_2_P3_fixed" type="fixed">
    <origin xyz="0.03480234575543871 0.015123439459970613 0.0020194823147285344" />
    <parent link="finger_2_lever" />
    <child link="finger_2_P3" />
  </joint>
  <link name="finger_2_P11" />
  <joint name="finger_2_P11_fixed" type="fixed">
    <origin xyz="0.025643833714533784 0.01114358697050466 0.0014880396003262887" />
    <parent link="finger_2_lever" />
    <child link="finger_2_P11" />
  </joint>
  <link name="finger_2_cross_p6" />
  <joint name="finger_2_psi6" type="continuous">
    <origin xyz="0.02704369607129146 0.011751900379993963 0.030500000000000003" />
    <parent link="finger_2_coupler" />
    <child link="finger_2_cross_p6" />
    <axis xyz="-0.6374758500762288 -0.27701659806406964 -0.7189480822469724" />
  </joint>
  <link name="finger_2_P6" />
  <joint name="finger_2_P6_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p6" />
    <child link="finger_2_P6" />
  </joint>
  <link name="finger_2_rocker">
    <visual>
      <origin xyz="0.016265471194044256 0.007068197949058712 -0.006817259316517086" rpy="-3.141592653589793 -1.203811009436185 0.4099336321984777" />
      <geometry>
        <cylinder radius="0.002" length="0.03800000000000001" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_psi5" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p6" />
    <child link="finger_2_rocker" />
    <axis xyz="-0.39854845981385284 0.917147275621536 4.108344866866233e-17" />
  </joint>
  <link name="finger_2_P5" />
  <joint name="finger_2_P5_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_rocker" />
    <child link="finger_2_P5" />
  </joint>
  <link name="finger_2_P4" />
  <joint name="finger_2_P4_fixed" type="fixed">
    <origin xyz="0.013697238900247793 0.005952166693944182 -0.005740849950751227" />
    <parent link="finger_2_rocker" />
    <child link="finger_2_P4" />
  </joint>
  <link name="finger_2_P7" />
  <joint name="finger_2_P7_fixed" type="fixed">
    <origin xyz="0.03253094238808851 0.014136395898117424 -0.013634518633034172" />
    <parent link="finger_2_rocker" />
    <child link="finger_2_P7" />
  </joint>
  <link name="finger_2_rod_p3p4">
    <visual>
      <origin xyz="-0.010552553427595458 -0.0045856363830132155 0.02661983386726012" rpy="-0.3817710840008363 -0.14753125749794008 1.6297423852384945" />
      <geometry>
        <cylinder radius="0.002" length="0.058" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_rod_p3" type="continuous">
    <origin xyz="0.03480234575543871 0.015123439459970613 0.0020194823147285344" />
    <parent link="finger_2_lever" />
    <child link="finger_2_rod_p3p4" />
    <axis xyz="0.39854845981385284 -0.917147275621536 -4.108344866866233e-17" />
  </joint>
  <link name="finger_2_P4_b" />
  <joint name="finger_2_P4_b_fixed" type="fixed">
    <origin xyz="-0.021105106855190917 -0.009171272766026431 0.05323966773452024" />
    <parent link="finger_2_rod_p3p4" />
    <child link="finger_2_P4_b" />
  </joint>
  <link name="finger_2_cross_p7" />
  <joint name="finger_2_rod_p7a" type="continuous">
    <origin xyz="0.03253094238808851 0.014136395898117424 -0.013634518633034172" />
    <parent link="finger_2_rocker" />
    <child link="finger_2_cross_p7" />
    <axis xyz="0.39854845981385284 -0.917147275621536 -3.102768917991882e-17" />
  </joint>
  <link name="finger_2_rod_p7p8">
    <visual>
      <origin xyz="-0.00892829298907196 -0.0038798102705478905 0.027317259316517087" rpy="-0.318568934365247 -0.1275119928442645 1.6127115963731495" />
      <geometry>
        <cylinder radius="0.002" length="0.057999999999999996" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_rod_p7b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p7" />
    <child link="finger_2_rod_p7p8" />
    <axis xyz="0.8639293089514024 0.3754224698942589 0.3356845516750013" />
  </joint>
  <link name="finger_2_P8_b" />
  <joint name="finger_2_P8_b_fixed" type="fixed">
    <origin xyz="-0.01785658597814392 -0.007759620541095781 0.054634518633034174" />
    <parent link="finger_2_rod_p7p8" />
    <child link="finger_2_P8_b" />
  </joint>
  <link name="finger_2_cross_p9" />
  <joint name="finger_2_actuator_p9a" type="continuous">
    <origin xyz="0.031902546943735594 0.03615399464433528 -0.09994295399950295" />
    <parent link="hand" />
    <child link="finger_2_cross_p9" />
    <axis xyz="0.3985484598138529 -0.917147275621536 -1.6372470740833464e-17" />
  </joint>
  <link name="finger_2_actuator_cylinder">
    <visual>
      <origin xyz="0.010777982539049324 0.004683597122313515 0.03803662259993597" rpy="0.27795319548828096 0.11343361876877785 1.6030828365656344" />
      <geometry>
        <cylinder radius="0.002" length="0.07962124461288345" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_actuator_p9b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_cross_p9" />
    <child link="finger_2_actuator_cylinder" />
    <axis xyz="0.8762783089108123 0.38078875625293435 -0.29518849646243006" />
  </joint>
  <link name="finger_2_P9" />
  <joint name="finger_2_P9_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_actuator_cylinder" />
    <child link="finger_2_P9" />
  </joint>
  <link name="finger_2_actuator_piston">
    <visual>
      <origin xyz="-0.009340918200509411 -0.004059117506005048 -0.03296507291994451" rpy="0.27795319548828085 0.11343361876877793 1.6030828365656344" />
      <geometry>
        <cylinder radius="0.002" length="0.06900507866449898" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_2_actuator" type="prismatic">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_2_actuator_cylinder" />
    <child link="finger_2_actuator_piston" />
    <axis xyz="0.27073132532533517 0.11764692061986846 0.9554390360228379" />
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
      <origin xyz="-3.469446951953614e-18 1.734723475976807e-18 0.0" rpy="1.1608626945964184 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.030881484822726697" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="-0.013521848035645729 0.005875950189996985 0.015250000000000001" rpy="-0.7452655588743796 0.20878569504645952 1.381809850008516" />
      <geometry>
        <cylinder radius="0.002" length="0.04242309111483612" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_theta1" type="revolute">
    <origin xyz="0.035 -0.0375 0.0" rpy="0.39101651329330067 0.7199954815207285 0.14880786448337519" />
    <parent link="hand" />
    <child link="finger_3_proximal_base" />
    <axis xyz="-0.3985484598138531 -0.9171472756215359 -0.0" />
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
    <origin xyz="-0.027043696071291458 0.01175190037999397 0.030500000000000003" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_C" />
  </joint>
  <link name="finger_3_alpha_a">
    <visual>
      <origin xyz="0.03319758017772276 0.0024095344561618354 3.469446951953614e-18" rpy="-0.4099336321984781 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.03319758017772276 0.0024095344561618354 3.469446951953614e-18" rpy="-0.4099336321984781 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_3_theta2" type="revolute">
    <origin xyz="-0.027043696071291458 0.01175190037999397 0.030500000000000003" rpy="1.1676947637566408 0.7934755262782165 -0.985356361032379" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_alpha_a" />
    <axis xyz="0.7353429535936146 0.05337238962280195 -0.6755902076156604" />
    <limit lower="-2.5108283394740387" upper="-1.310828339474039" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_3_O2" />
  <joint name="finger_3_O2_fixed" type="fixed">
    <origin xyz="0.03319758017772276 0.002409534456161832 -0.030500000000000003" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_O2" />
  </joint>
  <link name="finger_3_O3" />
  <joint name="finger_3_O3_fixed" type="fixed">
    <origin xyz="0.03319758017772276 0.002409534456161839 0.030500000000000003" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_O3" />
  </joint>
  <link name="finger_3_S1" />
  <joint name="finger_3_S1_fixed" type="fixed">
    <origin xyz="0.03319758017772276 0.0024095344561618354 0.0" rpy="-0.4099336321984781 -1.5707963267948966 0.0" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_S1" />
  </joint>
  <link name="finger_3_S1_face" />
  <joint name="finger_3_S1_face_fixed" type="fixed">
    <origin xyz="0.029528991075236613 0.004003728295417248 3.469446951953614e-18" rpy="-0.4099336321984781 -1.5707963267948966 0.0" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_S1_face" />
  </joint>
  <link name="finger_3_coupler">
    <visual>
      <origin xyz="0.027043696071291458 -0.011751900379993968 0.030500000000000003" rpy="1.1608626945964189 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.030881484822726707" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_coupler" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_alpha_a" />
    <child link="finger_3_coupler" />
    <axis xyz="-0.7353429535936147 -0.053372389622802115 -0.6755902076156604" />
  </joint>
  <link name="finger_3_O4" />
  <joint name="finger_3_O4_fixed" type="fixed">
    <origin xyz="0.020889811964860158 -0.025913335216149774 0.030500000000000003" />
    <parent link="finger_3_coupler" />
    <child link="finger_3_O4" />
  </joint>
  <link name="finger_3_O6" />
  <joint name="finger_3_O6_fixed" type="fixed">
    <origin xyz="0.027043696071291458 -0.01175190037999397 0.030500000000000003" />
    <parent link="finger_3_coupler" />
    <child link="finger_3_O6" />
  </joint>
  <link name="finger_3_alpha_b">
    <visual>
      <origin xyz="0.020889811964860155 -0.025913335216149767 3.469446951953614e-18" rpy="-0.4099336321984783 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.020889811964860155 -0.025913335216149767 3.469446951953614e-18" rpy="-0.4099336321984783 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.061 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_3_alpha_b" type="continuous">
    <origin xyz="-0.027043696071291458 0.01175190037999397 0.030500000000000003" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_alpha_b" />
    <axis xyz="-0.46271975089809747 0.5739932956948466 0.6755902076156604" />
  </joint>
  <link name="finger_3_O5" />
  <joint name="finger_3_O5_fixed" type="fixed">
    <origin xyz="0.02088981196486015 -0.025913335216149767 -0.030500000000000003" />
    <parent link="finger_3_alpha_b" />
    <child link="finger_3_O5" />
  </joint>
  <link name="finger_3_O4_b" />
  <joint name="finger_3_O4_b_fixed" type="fixed">
    <origin xyz="0.020889811964860158 -0.025913335216149774 0.030500000000000003" />
    <parent link="finger_3_alpha_b" />
    <child link="finger_3_O4_b" />
  </joint>
  <link name="finger_3_S2" />
  <joint name="finger_3_S2_fixed" type="fixed">
    <origin xyz="0.02088981196486015 -0.025913335216149774 0.0" rpy="-0.4099336321984783 -1.5707963267948966 0.0" />
    <parent link="finger_3_alpha_b" />
    <child link="finger_3_S2" />
  </joint>
  <link name="finger_3_S2_face" />
  <joint name="finger_3_S2_face_fixed" type="fixed">
    <origin xyz="0.01722122286237401 -0.02431914137689435 3.469446951953614e-18" rpy="-0.4099336321984783 -1.5707963267948966 0.0" />
    <parent link="finger_3_alpha_b" />
    <child link="finger_3_S2_face" />
  </joint>
  <link name="finger_3_intermediate">
    <visual>
      <origin xyz="-6.938893903907228e-18 0.0 0.02050000000000001" rpy="-0.4099336321984779 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-6.938893903907228e-18 0.0 0.02050000000000001" rpy="-0.4099336321984779 -1.5707963267948963 0.0" />
      <geometry>
        <box size="0.041 0.008 0.008" />
      </geometry>
    </collision>
  </link>
  <joint name="finger_3_theta6" type="revolute">
    <origin xyz="0.027043696071291458 -0.01175190037999397 0.030500000000000003" rpy="-2.7738154168652422 -0.6912176918755659 2.1879900487389956" />
    <parent link="finger_3_coupler" />
    <child link="finger_3_intermediate" />
    <axis xyz="-0.398548459813853 -0.9171472756215364 -0.0" />
    <limit lower="-2.3730840468866323" upper="-0.7730840468866322" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_3_O7" />
  <joint name="finger_3_O7_fixed" type="fixed">
    <origin xyz="-6.938893903907228e-18 0.0 0.041" />
    <parent link="finger_3_intermediate" />
    <child link="finger_3_O7" />
  </joint>
  <link name="finger_3_S3" />
  <joint name="finger_3_S3_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.020499999999999997" rpy="-0.4099336321984779 -1.5707963267948963 0.0" />
    <parent link="finger_3_intermediate" />
    <child link="finger_3_S3" />
  </joint>
  <link name="finger_3_S3_face" />
  <joint name="finger_3_S3_face_fixed" type="fixed">
    <origin xyz="-0.0036685891024861514 0.0015941938392554159 0.02050000000000001" rpy="-0.4099336321984779 -1.5707963267948963 0.0" />
    <parent link="finger_3_intermediate" />
    <child link="finger_3_S3_face" />
  </joint>
  <link name="finger_3_distal">
    <visual>
      <origin xyz="0.0 0.0 0.019000000000000003" rpy="-0.4099336321984779 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.019000000000000003" rpy="-0.4099336321984779 -1.5707963267948966 0.0" />
      <geometry>
        <box size="0.038 0.008 0.008" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0.007337178204972296 -0.0031883876785108248 0.0" rpy="2.7316590213913154 -1.5707963267948966 0.0" />
      <geometry>
        <cylinder radius="0.002" length="0.016000000000000014" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_theta7" type="revolute">
    <origin xyz="-6.938893903907228e-18 0.0 0.041" rpy="1.5707963267948983 1.1608626945964189 1.1608626945964204" />
    <parent link="finger_3_intermediate" />
    <child link="finger_3_distal" />
    <axis xyz="-0.398548459813853 -0.9171472756215364 -0.0" />
    <limit lower="1.5707963267948966" upper="3.1707963267948966" effort="0" velocity="10.0" />
  </joint>
  <link name="finger_3_P8" />
  <joint name="finger_3_P8_fixed" type="fixed">
    <origin xyz="0.014674356409944592 -0.0063767753570216495 0.0" />
    <parent link="finger_3_distal" />
    <child link="finger_3_P8" />
  </joint>
  <link name="finger_3_S4" />
  <joint name="finger_3_S4_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.019000000000000003" rpy="-0.4099336321984779 -1.5707963267948966 0.0" />
    <parent link="finger_3_distal" />
    <child link="finger_3_S4" />
  </joint>
  <link name="finger_3_S4_face" />
  <joint name="finger_3_S4_face_fixed" type="fixed">
    <origin xyz="-0.0036685891024861444 0.0015941938392554159 0.019000000000000003" rpy="-0.4099336321984779 -1.5707963267948966 0.0" />
    <parent link="finger_3_distal" />
    <child link="finger_3_S4_face" />
  </joint>
  <link name="finger_3_cross_p1" />
  <joint name="finger_3_psi1" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_proximal_base" />
    <child link="finger_3_cross_p1" />
    <axis xyz="0.6374758500762285 -0.2770165980640698 -0.7189480822469724" />
  </joint>
  <link name="finger_3_lever">
    <visual>
      <origin xyz="0.017401172877719348 -0.007561719729985306 0.0010097411573642672" rpy="0.0 -1.5176270074925884 2.731659021391315" />
      <geometry>
        <cylinder radius="0.002" length="0.03799999999999999" />
      </geometry>
    </visual>
    <visual>
      <origin xyz="0.012821916857266892 -0.005571793485252333 0.0007440198001631444" rpy="0.0 -1.5176270074925884 2.731659021391315" />
      <geometry>
        <cylinder radius="0.002" length="0.028000000000000004" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_psi2" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p1" />
    <child link="finger_3_lever" />
    <axis xyz="-0.39854845981385306 -0.9171472756215359 4.108344866866233e-17" />
  </joint>
  <link name="finger_3_P2" />
  <joint name="finger_3_P2_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_lever" />
    <child link="finger_3_P2" />
  </joint>
  <link name="finger_3_P3" />
  <joint name="finger_3_P3_fixed" type="fixed">
    <origin xyz="0.034802345755438696 -0.015123439459970613 0.0020194823147285344" />
    <parent link="finger_3_lever" />
    <child link="finger_3_P3" />
  </joint>
  <link name="finger_3_P11" />
  <joint name="finger_3_P11_fixed" type="fixed">
    <origin xyz="0.025643833714533784 -0.011143586970504667 0.0014880396003262887" />
    <parent link="finger_3_lever" />
    <child link="finger_3_P11" />
  </joint>
  <link name="finger_3_cross_p6" />
  <joint name="finger_3_psi6" type="continuous">
    <origin xyz="0.027043696071291458 -0.01175190037999397 0.030500000000000003" />
    <parent link="finger_3_coupler" />
    <child link="finger_3_cross_p6" />
    <axis xyz="0.6374758500762286 -0.27701659806406975 0.7189480822469724" />
  </joint>
  <link name="finger_3_P6" />
  <joint name="finger_3_P6_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p6" />
    <child link="finger_3_P6" />
  </joint>
  <link name="finger_3_rocker">
    <visual>
      <origin xyz="0.01626547119404425 -0.007068197949058715 -0.006817259316517086" rpy="3.141592653589793 -1.203811009436185 -0.40993363219847817" />
      <geometry>
        <cylinder radius="0.002" length="0.038000000000000006" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_psi5" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p6" />
    <child link="finger_3_rocker" />
    <axis xyz="0.39854845981385306 0.9171472756215359 -4.108344866866233e-17" />
  </joint>
  <link name="finger_3_P5" />
  <joint name="finger_3_P5_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_rocker" />
    <child link="finger_3_P5" />
  </joint>
  <link name="finger_3_P4" />
  <joint name="finger_3_P4_fixed" type="fixed">
    <origin xyz="0.013697238900247787 -0.005952166693944182 -0.005740849950751227" />
    <parent link="finger_3_rocker" />
    <child link="finger_3_P4" />
  </joint>
  <link name="finger_3_P7" />
  <joint name="finger_3_P7_fixed" type="fixed">
    <origin xyz="0.0325309423880885 -0.01413639589811743 -0.013634518633034172" />
    <parent link="finger_3_rocker" />
    <child link="finger_3_P7" />
  </joint>
  <link name="finger_3_rod_p3p4">
    <visual>
      <origin xyz="-0.010552553427595455 0.0045856363830132155 0.02661983386726012" rpy="-0.3817710840008362 0.14753125749794008 1.5118502683512989" />
      <geometry>
        <cylinder radius="0.002" length="0.058" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_rod_p3" type="continuous">
    <origin xyz="0.034802345755438696 -0.015123439459970613 0.0020194823147285344" />
    <parent link="finger_3_lever" />
    <child link="finger_3_rod_p3p4" />
    <axis xyz="-0.39854845981385306 -0.9171472756215359 4.108344866866233e-17" />
  </joint>
  <link name="finger_3_P4_b" />
  <joint name="finger_3_P4_b_fixed" type="fixed">
    <origin xyz="-0.02110510685519091 0.009171272766026431 0.05323966773452024" />
    <parent link="finger_3_rod_p3p4" />
    <child link="finger_3_P4_b" />
  </joint>
  <link name="finger_3_cross_p7" />
  <joint name="finger_3_rod_p7a" type="continuous">
    <origin xyz="0.0325309423880885 -0.01413639589811743 -0.013634518633034172" />
    <parent link="finger_3_rocker" />
    <child link="finger_3_cross_p7" />
    <axis xyz="0.3985484598138531 0.917147275621536 -2.5776412964293828e-17" />
  </joint>
  <link name="finger_3_rod_p7p8">
    <visual>
      <origin xyz="-0.008928292989071957 0.0038798102705478905 0.027317259316517087" rpy="-0.3185689343652469 0.1275119928442645 1.5288810572166438" />
      <geometry>
        <cylinder radius="0.002" length="0.057999999999999996" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_rod_p7b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p7" />
    <child link="finger_3_rod_p7p8" />
    <axis xyz="-0.8639293089514024 0.37542246989425915 -0.3356845516750013" />
  </joint>
  <link name="finger_3_P8_b" />
  <joint name="finger_3_P8_b_fixed" type="fixed">
    <origin xyz="-0.017856585978143914 0.007759620541095781 0.054634518633034174" />
    <parent link="finger_3_rod_p7p8" />
    <child link="finger_3_P8_b" />
  </joint>
  <link name="finger_3_cross_p9" />
  <joint name="finger_3_actuator_p9a" type="continuous">
    <origin xyz="0.0319025469437356 -0.03615399464433528 -0.09994295399950295" />
    <parent link="hand" />
    <child link="finger_3_cross_p9" />
    <axis xyz="0.3985484598138531 0.9171472756215359 -2.1085371407255372e-17" />
  </joint>
  <link name="finger_3_actuator_cylinder">
    <visual>
      <origin xyz="0.010777982539049321 -0.004683597122313518 0.03803662259993597" rpy="0.27795319548828096 -0.11343361876877793 1.5385098170241587" />
      <geometry>
        <cylinder radius="0.002" length="0.07962124461288345" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_actuator_p9b" type="continuous">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_cross_p9" />
    <child link="finger_3_actuator_cylinder" />
    <axis xyz="-0.8762783089108122 0.38078875625293457 0.2951884964624301" />
  </joint>
  <link name="finger_3_P9" />
  <joint name="finger_3_P9_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_actuator_cylinder" />
    <child link="finger_3_P9" />
  </joint>
  <link name="finger_3_actuator_piston">
    <visual>
      <origin xyz="-0.009340918200509411 0.004059117506005051 -0.03296507291994451" rpy="0.27795319548828085 -0.11343361876877803 1.5385098170241587" />
      <geometry>
        <cylinder radius="0.002" length="0.06900507866449898" />
      </geometry>
    </visual>
  </link>
  <joint name="finger_3_actuator" type="prismatic">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_actuator_cylinder" />
    <child link="finger_3_actuator_piston" />
    <axis xyz="0.27073132532533517 -0.11764692061986853 0.9554390360228379" />
    <limit lower="0.08997738601864896" upper="0.12899999106867" effort="20.0" velocity="10.0" />
  </joint>
  <link name="finger_3_P11_b" />
  <joint name="finger_3_P11_b_fixed" type="fixed">
    <origin xyz="0.0 0.0 0.0" />
    <parent link="finger_3_actuator_piston" />
    <child link="finger_3_P11_b" />
  </joint>
</robot>
