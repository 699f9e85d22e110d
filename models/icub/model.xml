<!-- Written by `cpwalk robot import` from models/icub/icub.urdf (docs/porting.md): import again rather than edit this file. -->
<mujoco model="iCub">
    <option timestep="0.001" gravity="0 0 -9.81" integrator="implicit"/>
    <compiler angle="radian" autolimits="true"/>
    <size njmax="600" nconmax="200"/>
    <default/>
    <worldbody>
        <light name="sun" pos="1 -1 3" dir="-0.3 0.3 -1" directional="true"/>
        <geom name="floor" type="plane" size="0 0 0.05" rgba="0.75 0.77 0.79 1" contype="1" conaffinity="3" friction="0.9 0.005 0.0001" solref="0.02 1" solimp="0.95 0.99 0.001"/>
        <body name="pelvis" pos="0 0 0">
            <freejoint name="root"/>
            <inertial pos="-0.0248821 -0.000103947 -0.0440806" quat="-0.698965 0.697807 -0.1112 -0.110213" mass="5.09143" diaginertia="0.0254684 0.0196552 0.0139679"/>
            <geom size="0.05 0.09 0.05" pos="-0.025 0 -0.045" type="box" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
            <body name="r_hip_1" pos="-0.0064515 -0.026 -0.119913">
                <inertial pos="-0.0005145 -0.0380753 -7.1e-05" quat="-0.707742 0.702832 -0.0481733 -0.0529838" mass="0.919978" diaginertia="0.000580144 0.000574638 0.000404252"/>
                <joint name="r_hip_pitch" pos="0 0 0" axis="0 -1 0" range="-0.785398 2.33874" damping="5" armature="0.03"/>
                <body name="r_hip_2" pos="0 -0.0441 0">
                    <inertial pos="-0.0009315 8.1e-06 -0.044809" quat="0.0432758 0.705931 0.705643 0.0430876" mass="0.413242" diaginertia="0.00046914 0.000304301 0.000276698"/>
                    <joint name="r_hip_roll" pos="0 0 0" axis="-1 0 0" range="-0.349066 2.0944" damping="5" armature="0.03"/>
                    <body name="r_hip_3" pos="-0.0009363 1.39e-05 -0.0743" quat="1.32679e-06 1 0 0">
                        <inertial pos="-0.000123 -0.0002823 0.008718" quat="0.707546 0.00765888 0.706457 -0.0154681" mass="0.126212" diaginertia="5.69987e-05 3.2791e-05 3.26447e-05"/>
                        <body name="r_upper_leg" pos="0 0 0.0144" quat="1.32679e-06 -1 0 0">
                            <inertial pos="0.0034 -2.91e-05 -0.078954" quat="-0.0186293 0.770047 0.637712 -0.00226868" mass="1.8035" diaginertia="0.00648123 0.00647057 0.00145231"/>
                            <joint name="r_hip_yaw" pos="0 0 0" axis="0 0 -1" range="-1.39626 1.39626" damping="5" armature="0.03"/>
                            <geom size="0.045 0.055" pos="0 0 -0.075" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                            <body name="r_lower_leg" pos="0 0 -0.145825">
                                <inertial pos="0.0012364 -0.0035131 -0.088794" quat="-0.0357731 0.992736 -0.105356 -0.0457838" mass="1.472" diaginertia="0.00461205 0.00424223 0.0014802"/>
                                <joint name="r_knee" pos="0 0 0" axis="0 -1 0" range="-2.16421 0.0698132" damping="5" armature="0.03"/>
                                <geom size="0.04 0.08" pos="0 0 -0.095" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                <body name="r_ankle_1" pos="0 0 -0.2005">
                                    <inertial pos="0.0151436 -0.0008686 4.2e-05" quat="-0.0974699 0.706466 0.0994608 0.693911" mass="0.6803" diaginertia="0.000448682 0.000413265 0.000299542"/>
                                    <joint name="r_ankle_pitch" pos="0 0 0" axis="0 1 0" range="-0.610865 0.610865" damping="5" armature="0.03"/>
                                    <body name="r_ankle_2" pos="0 0 0">
                                        <inertial pos="0.0011446 3.6e-06 -0.03852" quat="0.511116 0.488781 0.488953 0.510665" mass="0.265122" diaginertia="0.000327222 0.000248475 0.000150747"/>
                                        <joint name="r_ankle_roll" pos="0 0 0" axis="-1 0 0" range="-0.436332 0.436332" damping="5" armature="0.03"/>
                                        <body name="r_foot" pos="-0.0035 0 -0.0605" quat="1.32679e-06 1 0 0">
                                            <inertial pos="0.0336001 0.0053719 -0.001147" quat="0.704321 0.0203206 0.709212 -0.0231685" mass="0.382866" diaginertia="0.00141445 0.00121302 0.000269981"/>
                                            <geom size="0.08 0.036 0.0005" pos="0.03 0.005 0.014" type="box" name="r_sole_geom" contype="1" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                            <site name="r_sole" pos="0.03 0.005000000000000003 0.014500000000000048" quat="1.3267899999988322e-06 -0.9999999999991198 -0 -0" size="0.01"/>
                                        </body>
                                    </body>
                                </body>
                            </body>
                        </body>
                    </body>
                </body>
            </body>
            <body name="l_hip_1" pos="-0.0064515 0.026 -0.119913">
                <inertial pos="-0.0005108 0.0380923 -8.3e-05" quat="-0.701948 0.706519 -0.0657574 -0.0614521" mass="0.919725" diaginertia="0.000579182 0.000573129 0.000404525"/>
                <joint name="l_hip_pitch" pos="0 0 0" axis="0 -1 0" range="-0.785398 2.33874" damping="5" armature="0.03"/>
                <body name="l_hip_2" pos="0 0.0441 0">
                    <inertial pos="-0.0011063 1.73e-05 -0.044574" quat="0.0786376 0.702598 0.702724 0.0796945" mass="0.415987" diaginertia="0.000475741 0.000309367 0.000278289"/>
                    <joint name="l_hip_roll" pos="0 0 0" axis="1 0 0" range="-0.349066 2.0944" damping="5" armature="0.03"/>
                    <body name="l_hip_3" pos="-0.0008302 7.52e-05 -0.0743" quat="1.32679e-06 1 0 0">
                        <inertial pos="-0.0001229 -0.0002823 0.008718" quat="0.707546 0.00765888 0.706457 -0.0154681" mass="0.126212" diaginertia="5.69987e-05 3.2791e-05 3.26447e-05"/>
                        <body name="l_upper_leg" pos="0 0 0.0144" quat="1.32679e-06 -1 0 0">
                            <inertial pos="0.0033869 0.0001018 -0.078916" quat="-0.00155224 0.681555 0.731536 -0.0183299" mass="1.8084" diaginertia="0.00648824 0.00647988 0.00145571"/>
                            <joint name="l_hip_yaw" pos="0 0 0" axis="0 0 1" range="-1.39626 1.39626" damping="5" armature="0.03"/>
                            <geom size="0.045 0.055" pos="0 0 -0.075" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                            <body name="l_lower_leg" pos="0 0 -0.145825">
                                <inertial pos="0.0009998 0.0034969 -0.088567" quat="0.0377007 0.991171 0.120147 -0.0415128" mass="1.4724" diaginertia="0.0046085 0.00423617 0.0014846"/>
                                <joint name="l_knee" pos="0 0 0" axis="0 -1 0" range="-2.16421 0.0698132" damping="5" armature="0.03"/>
                                <geom size="0.04 0.08" pos="0 0 -0.095" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                <body name="l_ankle_1" pos="0 0 -0.2005">
                                    <inertial pos="0.0151531 0.000902 4.2e-05" quat="0.0942716 0.706108 -0.103689 0.694098" mass="0.6798" diaginertia="0.000447943 0.000413255 0.000298766"/>
                                    <joint name="l_ankle_pitch" pos="0 0 0" axis="0 1 0" range="-0.610865 0.610865" damping="5" armature="0.03"/>
                                    <body name="l_ankle_2" pos="0 0 0">
                                        <inertial pos="0.0011447 3.6e-06 -0.03852" quat="0.511116 0.488781 0.488953 0.510665" mass="0.265122" diaginertia="0.000327222 0.000248475 0.000150747"/>
                                        <joint name="l_ankle_roll" pos="0 0 0" axis="1 0 0" range="-0.436332 0.436332" damping="5" armature="0.03"/>
                                        <body name="l_foot" pos="-0.0035 0 -0.0605" quat="1.32679e-06 1 0 0">
                                            <inertial pos="0.0336669 -0.0053735 -0.001164" quat="0.704376 -0.0202987 0.70916 0.0230995" mass="0.382968" diaginertia="0.00141717 0.00121598 0.000270234"/>
                                            <geom size="0.08 0.036 0.0005" pos="0.03 -0.005 0.014" type="box" name="l_sole_geom" contype="1" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                            <site name="l_sole" pos="0.03 -0.005000000000000005 0.01450000000000005" quat="1.3267899999988322e-06 -0.9999999999991198 -0 -0" size="0.01"/>
                                        </body>
                                    </body>
                                </body>
                            </body>
                        </body>
                    </body>
                </body>
            </body>
            <body name="torso_1" pos="0 -0.0270463 0" quat="0.499998 0.5 0.500002 0.5">
                <inertial pos="0.0270921 0.029148 -0.0004398" quat="0.99901 0.0379433 0.00514218 -0.0226347" mass="0.67144" diaginertia="0.000409169 0.000384587 0.00029894"/>
                <joint name="torso_pitch" pos="0 0 0" axis="1 0 0" range="-0.349066 1.22173" damping="3" armature="0.03"/>
                <body name="torso_2" pos="0.0270463 0.032 -0.0573446">
                    <inertial pos="-0.000113508 0.0361525 0.0570963" quat="0.706739 0.707474 -0.000124378 0.000167074" mass="0.425685" diaginertia="0.000829234 0.000604802 0.000436517"/>
                    <joint name="torso_roll" pos="0 0 0" axis="0 0 -1" range="-0.523599 0.523599" damping="3" armature="0.03"/>
                    <body name="chest" pos="0 0.05 0.0628421">
                        <inertial pos="0.000188619 0.073091 -0.0472381" quat="0.715214 -0.0122674 0.00447105 0.698784" mass="7.638" diaginertia="0.0440944 0.0430339 0.0260441"/>
                        <joint name="torso_yaw" pos="0 0 0" axis="0 -1 0" range="-0.872665 0.872665" damping="3" armature="0.03"/>
                        <geom size="0.1 0.09 0.065" pos="0 0.075 -0.04" type="box" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                        <body name="neck_1" pos="-0.0143 0.172797 0.0053118">
                            <inertial pos="0.0143706 0.006567 -0.0063842" quat="0.618444 0.343495 -0.336187 0.621704" mass="0.125793" diaginertia="5.35329e-05 4.0648e-05 3.28111e-05"/>
                            <joint name="neck_pitch" pos="0 0 0" axis="-1 0 0" range="-0.698132 0.383972" damping="1" armature="0.01"/>
                            <body name="neck_2" pos="0.0143 0.0095 0.0208">
                                <inertial pos="-8.8573e-05 0.035225 -0.0195453" quat="0.757096 0.65307 -0.0139581 0.0104766" mass="0.177087" diaginertia="0.000117961 0.000106627 3.89426e-05"/>
                                <joint name="neck_roll" pos="0 0 0" axis="0 0 1" range="-0.349066 0.349066" damping="1" armature="0.01"/>
                                <body name="head" pos="0 -0.022344 -0.0208">
                                    <inertial pos="-0.000574158 0.113511 -0.0075392" quat="0.995846 0.0892117 -0.017528 -0.00506802" mass="1.50691" diaginertia="0.00680747 0.00640004 0.00472579"/>
                                    <joint name="neck_yaw" pos="0 0 0" axis="0 1 0" range="-0.872665 0.872665" damping="1" armature="0.01"/>
                                    <geom size="0.07" pos="0 0.11 -0.01" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                </body>
                            </body>
                        </body>
                        <body name="r_shoulder_1" pos="-0.120016 0.0928 0.0079693" quat="1.28159e-06 0.258819 -3.434e-07 0.965926">
                            <inertial pos="-0.0122656 3.2e-05 -0.00321064" quat="0.991582 -0.00229882 0.129459 5.19486e-05" mass="0.114862" diaginertia="2.33988e-05 2.29585e-05 9.0666e-06"/>
                            <joint name="r_shoulder_pitch" pos="0 0 0" axis="-0.965926 0 0.258819" range="-1.66679 0.174533" damping="1" armature="0.01"/>
                            <body name="r_shoulder_2" pos="-0.00758047 0 0.0142102" quat="0.707106 -0.183013 5.82754e-07 -0.683014">
                                <inertial pos="-0.0214142 0.000271725 -0.0194402" quat="0.704599 -0.0602865 -0.0685906 0.703705" mass="0.238162" diaginertia="0.00020654 0.000160519 0.000103049"/>
                                <joint name="r_shoulder_roll" pos="0 0 0" axis="-0.258819 0 -0.965926" range="0 2.80649" damping="1" armature="0.01"/>
                                <body name="r_shoulder_3" pos="-0.0253461 2.3e-07 -0.00538765" quat="0.991445 -0.126079 -1.73075e-08 0.0337826">
                                    <inertial pos="-0.0267621 -7e-06 0.0146999" quat="0.230461 0.752293 0.519904 0.332631" mass="0.35913" diaginertia="0.000197912 0.000196583 9.74054e-05"/>
                                    <joint name="r_shoulder_yaw" pos="0 0 0" axis="0.965926 0 -0.258819" range="-0.645772 1.39626" damping="1" armature="0.01"/>
                                    <body name="r_upper_arm" pos="-0.0508973 0 0.029167" quat="0.793352 0 -0.608763 0">
                                        <inertial pos="-0.006087 0.000126 0.0293121" quat="0.138876 0.699229 0.688143 0.135101" mass="0.745104" diaginertia="0.000668512 0.000600751 0.000508005"/>
                                        <geom size="0.03 0.06" pos="0 0 0.02" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                        <body name="r_elbow_1" pos="0 -0.0224999 0.07926" quat="0.793352 0 0.608763 0">
                                            <inertial pos="-0.00673913 0.0188019 -0.00465769" quat="0.295629 0.434098 -0.475293 0.705875" mass="0.267903" diaginertia="0.000102099 7.94315e-05 5.53338e-05"/>
                                            <joint name="r_elbow" pos="0 0 0" axis="0 1 0" range="0.261799 1.85005" damping="1" armature="0.01"/>
                                            <body name="r_forearm" pos="-0.0384624 0.0224999 -0.00522317">
                                                <inertial pos="-0.0404391 -0.000328 0.00532733" quat="0.380022 0.595027 0.594184 0.385319" mass="0.6347" diaginertia="0.000672292 0.000601594 0.000322074"/>
                                                <joint name="r_wrist_prosup" pos="0 0 0" axis="0.965926 0 -0.258819" range="-1.0472 1.0472" damping="0.5" armature="0.005"/>
                                                <geom size="0.028 0.05" pos="-0.05 0 0.012" quat="0.793352 0 -0.608763 0" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                                <body name="r_wrist_1" pos="-0.103505 7e-06 0.0251977">
                                                    <inertial pos="0.000986102 -0.001176 0.00410133" quat="0.992759 -0.021213 0.117832 0.00973047" mass="0.0362615" diaginertia="5.8045e-06 5.30557e-06 1.64283e-06"/>
                                                    <joint name="r_wrist_pitch" pos="0 0 0" axis="0.258819 0 0.965926" range="-1.39626 0.436332" damping="0.5" armature="0.005"/>
                                                    <body name="r_hand" pos="0.000634106 -0.0194999 0.00236652">
                                                        <inertial pos="-0.0646682 0.0056002 0.0226813" quat="0.393073 0.593285 0.514993 0.477796" mass="0.248289" diaginertia="0.000434752 0.000311161 0.000153598"/>
                                                        <joint name="r_wrist_yaw" pos="0 0 0" axis="0 1 0" range="-0.349066 0.436332" damping="0.5" armature="0.005"/>
                                                        <geom size="0.04 0.0125 0.03" pos="-0.06 0.005 0.02" quat="0.991445 0 -0.130526 0" type="box" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                                        <site name="r_hand" pos="0 0 0" quat="1.5006291613633982e-06 -0.7933540578953837 -2.669279265218871e-06 -0.6087604937999437" size="0.01"/>
                                                    </body>
                                                </body>
                                            </body>
                                        </body>
                                    </body>
                                </body>
                            </body>
                        </body>
                        <body name="l_shoulder_1" pos="0.120016 0.0928 0.0079693">
                            <inertial pos="-0.008985 -3.3e-05 -0.0088998" quat="0.991581 0.00246212 -0.129461 5.95195e-05" mass="0.114882" diaginertia="2.34132e-05 2.29715e-05 9.06799e-06"/>
                            <joint name="l_shoulder_pitch" pos="0 0 0" axis="0.965926 0 0.258819" range="-1.66679 0.174533" damping="1" armature="0.01"/>
                            <body name="l_shoulder_2" pos="-0.013671 0 0.0085204" quat="0.707106 0.183012 -2.41247e-07 -0.683014">
                                <inertial pos="0.0214746 0.000268958 -0.0194107" quat="0.698885 0.106286 0.0980974 0.700457" mass="0.238162" diaginertia="0.000222588 0.000163492 0.000116171"/>
                                <joint name="l_shoulder_roll" pos="0 0 0" axis="-0.258819 0 0.965926" range="0 2.80649" damping="1" armature="0.01"/>
                                <body name="l_shoulder_3" pos="0.0253143 1.1e-07 -0.00540062" quat="0.991445 -0.126079 1.73075e-08 -0.0337826">
                                    <inertial pos="0.0267984 -1.6e-05 0.0146957" quat="0.56843 0.316272 0.251492 0.716666" mass="0.35913" diaginertia="0.000197861 0.000196825 9.72778e-05"/>
                                    <joint name="l_shoulder_yaw" pos="0 0 0" axis="0.965926 0 0.258819" range="-0.645772 1.39626" damping="1" armature="0.01"/>
                                    <body name="l_upper_arm" pos="0.0509301 0 0.0291758" quat="1.05262e-06 0.608763 -8.07703e-07 0.793352">
                                        <inertial pos="-0.006121 -0.000189 0.0293684" quat="0.709213 0.13645 -0.137857 -0.677786" mass="0.746799" diaginertia="0.000670999 0.000602619 0.000508174"/>
                                        <geom size="0.03 0.06" pos="0 0 0.02" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                        <body name="l_elbow_1" pos="0 0.0339999 0.07926" quat="1.05262e-06 -0.608763 -8.07703e-07 -0.793352">
                                            <inertial pos="0.00673913 0.0303019 -0.00465769" quat="0.705809 0.475252 -0.434142 0.295788" mass="0.267903" diaginertia="0.000102106 7.94378e-05 5.53205e-05"/>
                                            <joint name="l_elbow" pos="0 0 0" axis="0 -1 0" range="0.261799 1.85005" damping="1" armature="0.01"/>
                                            <body name="l_forearm" pos="0.0384624 0.0339999 -0.00522317">
                                                <inertial pos="0.0404512 -0.000686 0.00532363" quat="0.589221 0.393032 0.373008 0.599341" mass="0.636185" diaginertia="0.000674371 0.000605037 0.000323383"/>
                                                <joint name="l_wrist_prosup" pos="0 0 0" axis="0.965926 0 0.258819" range="-1.0472 1.0472" damping="0.5" armature="0.005"/>
                                                <geom size="0.028 0.05" pos="0.05 0 0.012" quat="0.793352 0 0.608763 0" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                                <body name="l_wrist_1" pos="0.103428 7e-06 0.0254875">
                                                    <inertial pos="-0.000981314 -0.001178 0.00408346" quat="0.992792 -0.021121 -0.117575 -0.0096711" mass="0.0362152" diaginertia="5.80341e-06 5.30551e-06 1.64399e-06"/>
                                                    <joint name="l_wrist_pitch" pos="0 0 0" axis="0.258819 0 -0.965926" range="-1.39626 0.436332" damping="0.5" armature="0.005"/>
                                                    <body name="l_hand" pos="-0.000634106 -0.0194999 0.00236652">
                                                        <inertial pos="0.064768 0.0056304 0.0226602" quat="0.516738 0.476883 0.391516 0.593532" mass="0.247806" diaginertia="0.000434732 0.000311552 0.000153228"/>
                                                        <joint name="l_wrist_yaw" pos="0 0 0" axis="0 1 0" range="-0.349066 0.436332" damping="0.5" armature="0.005"/>
                                                        <geom size="0.04 0.0125 0.03" pos="0.06 0.005 0.02" quat="0.991445 0 0.130526 0" type="box" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                                        <site name="l_hand" pos="0 0 0" quat="0.6087602563715772 3.0935561218122405e-06 -0.7933542400794171 9.233080718650805e-07" size="0.01"/>
                                                    </body>
                                                </body>
                                            </body>
                                        </body>
                                    </body>
                                </body>
                            </body>
                        </body>
                    </body>
                </body>
            </body>
            <site name="imu" pos="0 0 0" quat="1 -0 -0 -0" size="0.01"/>
            <camera name="track" mode="trackcom" pos="1.7 -1.7 0.25" xyaxes="0.7071 0.7071 0 -0.0746 0.0746 0.9944"/>
        </body>
    </worldbody>
    <visual>
        <global offwidth="1280" offheight="720"/>
    </visual>
    <actuator>
        <general name="r_hip_pitch" joint="r_hip_pitch" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-0.785398 2.33874" forcelimited="true" forcerange="-55.5 55.5"/>
        <general name="r_hip_roll" joint="r_hip_roll" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-0.349066 2.0944" forcelimited="true" forcerange="-37 37"/>
        <general name="r_hip_yaw" joint="r_hip_yaw" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-1.39626 1.39626" forcelimited="true" forcerange="-37 37"/>
        <general name="r_knee" joint="r_knee" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-2.16421 0.0698132" forcelimited="true" forcerange="-37 37"/>
        <general name="r_ankle_pitch" joint="r_ankle_pitch" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-0.610865 0.610865" forcelimited="true" forcerange="-37 37"/>
        <general name="r_ankle_roll" joint="r_ankle_roll" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-0.436332 0.436332" forcelimited="true" forcerange="-37 37"/>
        <general name="l_hip_pitch" joint="l_hip_pitch" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-0.785398 2.33874" forcelimited="true" forcerange="-55.5 55.5"/>
        <general name="l_hip_roll" joint="l_hip_roll" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-0.349066 2.0944" forcelimited="true" forcerange="-37 37"/>
        <general name="l_hip_yaw" joint="l_hip_yaw" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-1.39626 1.39626" forcelimited="true" forcerange="-37 37"/>
        <general name="l_knee" joint="l_knee" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-2.16421 0.0698132" forcelimited="true" forcerange="-37 37"/>
        <general name="l_ankle_pitch" joint="l_ankle_pitch" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-0.610865 0.610865" forcelimited="true" forcerange="-37 37"/>
        <general name="l_ankle_roll" joint="l_ankle_roll" gainprm="3000" biastype="affine" biasprm="0 -3000 -30" ctrllimited="true" ctrlrange="-0.436332 0.436332" forcelimited="true" forcerange="-37 37"/>
        <general name="torso_pitch" joint="torso_pitch" gainprm="400" biastype="affine" biasprm="0 -400 -60" ctrllimited="true" ctrlrange="-0.349066 1.22173" forcelimited="true" forcerange="-40 40"/>
        <general name="torso_roll" joint="torso_roll" gainprm="400" biastype="affine" biasprm="0 -400 -60" ctrllimited="true" ctrlrange="-0.523599 0.523599" forcelimited="true" forcerange="-40 40"/>
        <general name="torso_yaw" joint="torso_yaw" gainprm="300" biastype="affine" biasprm="0 -300 -60" ctrllimited="true" ctrlrange="-0.872665 0.872665" forcelimited="true" forcerange="-25 25"/>
        <general name="neck_pitch" joint="neck_pitch" gainprm="50" biastype="affine" biasprm="0 -50 -2" ctrllimited="true" ctrlrange="-0.698132 0.383972" forcelimited="true" forcerange="-10 10"/>
        <general name="neck_roll" joint="neck_roll" gainprm="50" biastype="affine" biasprm="0 -50 -2" ctrllimited="true" ctrlrange="-0.349066 0.349066" forcelimited="true" forcerange="-10 10"/>
        <general name="neck_yaw" joint="neck_yaw" gainprm="50" biastype="affine" biasprm="0 -50 -2" ctrllimited="true" ctrlrange="-0.872665 0.872665" forcelimited="true" forcerange="-10 10"/>
        <general name="r_shoulder_pitch" joint="r_shoulder_pitch" gainprm="60" biastype="affine" biasprm="0 -60 -2" ctrllimited="true" ctrlrange="-1.66679 0.174533" forcelimited="true" forcerange="-20 20"/>
        <general name="r_shoulder_roll" joint="r_shoulder_roll" gainprm="60" biastype="affine" biasprm="0 -60 -2" ctrllimited="true" ctrlrange="0 2.80649" forcelimited="true" forcerange="-20 20"/>
        <general name="r_shoulder_yaw" joint="r_shoulder_yaw" gainprm="30" biastype="affine" biasprm="0 -30 -2" ctrllimited="true" ctrlrange="-0.645772 1.39626" forcelimited="true" forcerange="-10 10"/>
        <general name="r_elbow" joint="r_elbow" gainprm="30" biastype="affine" biasprm="0 -30 -2" ctrllimited="true" ctrlrange="0.261799 1.85005" forcelimited="true" forcerange="-10 10"/>
        <general name="r_wrist_prosup" joint="r_wrist_prosup" gainprm="10" biastype="affine" biasprm="0 -10 -0.5" ctrllimited="true" ctrlrange="-1.0472 1.0472" forcelimited="true" forcerange="-5 5"/>
        <general name="r_wrist_pitch" joint="r_wrist_pitch" gainprm="10" biastype="affine" biasprm="0 -10 -0.5" ctrllimited="true" ctrlrange="-1.39626 0.436332" forcelimited="true" forcerange="-5 5"/>
        <general name="r_wrist_yaw" joint="r_wrist_yaw" gainprm="10" biastype="affine" biasprm="0 -10 -0.5" ctrllimited="true" ctrlrange="-0.349066 0.436332" forcelimited="true" forcerange="-5 5"/>
        <general name="l_shoulder_pitch" joint="l_shoulder_pitch" gainprm="60" biastype="affine" biasprm="0 -60 -2" ctrllimited="true" ctrlrange="-1.66679 0.174533" forcelimited="true" forcerange="-20 20"/>
        <general name="l_shoulder_roll" joint="l_shoulder_roll" gainprm="60" biastype="affine" biasprm="0 -60 -2" ctrllimited="true" ctrlrange="0 2.80649" forcelimited="true" forcerange="-20 20"/>
        <general name="l_shoulder_yaw" joint="l_shoulder_yaw" gainprm="30" biastype="affine" biasprm="0 -30 -2" ctrllimited="true" ctrlrange="-0.645772 1.39626" forcelimited="true" forcerange="-10 10"/>
        <general name="l_elbow" joint="l_elbow" gainprm="30" biastype="affine" biasprm="0 -30 -2" ctrllimited="true" ctrlrange="0.261799 1.85005" forcelimited="true" forcerange="-10 10"/>
        <general name="l_wrist_prosup" joint="l_wrist_prosup" gainprm="10" biastype="affine" biasprm="0 -10 -0.5" ctrllimited="true" ctrlrange="-1.0472 1.0472" forcelimited="true" forcerange="-5 5"/>
        <general name="l_wrist_pitch" joint="l_wrist_pitch" gainprm="10" biastype="affine" biasprm="0 -10 -0.5" ctrllimited="true" ctrlrange="-1.39626 0.436332" forcelimited="true" forcerange="-5 5"/>
        <general name="l_wrist_yaw" joint="l_wrist_yaw" gainprm="10" biastype="affine" biasprm="0 -10 -0.5" ctrllimited="true" ctrlrange="-0.349066 0.436332" forcelimited="true" forcerange="-5 5"/>
    </actuator>
    <sensor>
        <force name="l_wrist_force" site="l_hand"/>
        <torque name="l_wrist_torque" site="l_hand"/>
        <force name="r_wrist_force" site="r_hand"/>
        <torque name="r_wrist_torque" site="r_hand"/>
        <gyro name="imu_gyro" site="imu"/>
        <accelerometer name="imu_acc" site="imu"/>
        <framequat name="imu_quat" objtype="site" objname="imu"/>
        <force name="l_foot_force" site="l_sole"/>
        <torque name="l_foot_torque" site="l_sole"/>
        <force name="r_foot_force" site="r_sole"/>
        <torque name="r_foot_torque" site="r_sole"/>
    </sensor>
    <keyframe>
        <key name="walk_ready" qpos="-0.00935656746996837 -4.4473311537993054e-05 0.6180730751548504 1 0 0 0 0.19339658771196394 0 0 -0.4707507 -0.2773541122880361 0 0.19339658771196394 0 0 -0.4707507 -0.2773541122880361 0 0 0 0 0 0 0 -0.52 0.52 0 0.785 0 0 0 -0.52 0.52 0 0.785 0 0 0" ctrl="0.19339658771196394 0 0 -0.4707507 -0.2773541122880361 0 0.19339658771196394 0 0 -0.4707507 -0.2773541122880361 0 0 0 0 0 0 0 -0.52 0.52 0 0.785 0 0 0 -0.52 0.52 0 0.785 0 0 0"/>
    </keyframe>
</mujoco>
