<!-- Written by `cpwalk robot import` from models/h1_2_like/h1_2_like.urdf (docs/porting.md): import again rather than edit this file. -->
<mujoco model="h1_2_like">
    <option timestep="0.001" gravity="0 0 -9.81" integrator="implicit"/>
    <compiler angle="radian" autolimits="true"/>
    <size njmax="600" nconmax="200"/>
    <default/>
    <worldbody>
        <light name="sun" pos="1 -1 3" dir="-0.3 0.3 -1" directional="true"/>
        <geom name="floor" type="plane" size="0 0 0.05" rgba="0.75 0.77 0.79 1" contype="1" conaffinity="3" friction="0.9 0.005 0.0001" solref="0.02 1" solimp="0.95 0.99 0.001"/>
        <body name="pelvis" pos="0 0 0">
            <freejoint name="root"/>
            <inertial pos="-0.0004 3.7e-05 -0.046864" quat="0.497097 0.496809 -0.503132 0.502925" mass="5.983" diaginertia="0.0531565 0.0491678 0.00902583"/>
            <geom size="0.06 0.13 0.06" pos="0 0 -0.04" type="box" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
            <body name="left_hip_yaw_link" pos="0 0.0875 -0.1632">
                <inertial pos="0 -0.026197 0.006647" quat="0.704899 -0.0553755 0.0548434 0.705013" mass="2.829" diaginertia="0.00574303 0.00455361 0.00349461"/>
                <joint name="l_hip_yaw" pos="0 0 0" axis="0 0 1" range="-0.43 0.43" damping="1" armature="0.1"/>
                <body name="left_hip_pitch_link" pos="0 0.0755 0">
                    <inertial pos="-0.00781 -0.004724 -6.3e-05" quat="0.701575 0.711394 0.0330266 0.0249149" mass="2.92" diaginertia="0.00560661 0.00445055 0.00385068"/>
                    <joint name="l_hip_pitch" pos="0 0 0" axis="0 1 0" range="-3.14 2.5" damping="1" armature="0.1"/>
                    <body name="left_hip_roll_link" pos="0 0 0">
                        <inertial pos="0.004171 -0.008576 -0.194509" quat="0.634842 0.0146079 0.0074063 0.772469" mass="4.962" diaginertia="0.0480229 0.0462788 0.00887409"/>
                        <joint name="l_hip_roll" pos="0 0 0" axis="1 0 0" range="-0.43 3.14" damping="1" armature="0.1"/>
                        <geom size="0.06 0.11" pos="0 0 -0.2" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                        <body name="left_knee_link" pos="0 0 -0.4">
                            <inertial pos="0.000179 0.000121 -0.168936" quat="0.416585 0.0104983 0.00514003 0.909021" mass="3.839" diaginertia="0.0391044 0.038959 0.00501125"/>
                            <joint name="l_knee" pos="0 0 0" axis="0 1 0" range="-0.12 2.19" damping="1" armature="0.1"/>
                            <geom size="0.04 0.1" pos="0 0 -0.2" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                            <body name="left_ankle_pitch_link" pos="0 0 -0.4">
                                <inertial pos="-0.000294 0 -0.010794" quat="0.999984 0 -0.00574445 0" mass="0.102" diaginertia="2.39454e-05 2.1837e-05 1.34126e-05"/>
                                <joint name="l_ankle_pitch" pos="0 0 0" axis="0 1 0" range="-0.897334 0.523598" damping="1" armature="0.1"/>
                                <body name="l_foot" pos="0 0 -0.02">
                                    <inertial pos="0.029589 0 -0.015973" quat="0 0.725858 0 0.687845" mass="0.747" diaginertia="0.00359178 0.00343534 0.000640307"/>
                                    <joint name="l_ankle_roll" pos="0 0 0" axis="1 0 0" range="-0.261799 0.261799" damping="1" armature="0.1"/>
                                    <geom name="l_sole_geom" type="box" size="0.11 0.04 0.01" pos="0.03 0 -0.0368" mass="0" contype="1" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                    <site name="l_sole" pos="0.03 0 -0.04679999999999995" quat="1 -0 -0 -0" size="0.01"/>
                                </body>
                            </body>
                        </body>
                    </body>
                </body>
            </body>
            <body name="right_hip_yaw_link" pos="0 -0.0875 -0.1632">
                <inertial pos="0 0.026197 0.006647" quat="0.705013 0.0548434 -0.0553755 0.704899" mass="2.829" diaginertia="0.00574303 0.00455361 0.00349461"/>
                <joint name="r_hip_yaw" pos="0 0 0" axis="0 0 1" range="-0.43 0.43" damping="1" armature="0.1"/>
                <body name="right_hip_pitch_link" pos="0 -0.0755 0">
                    <inertial pos="-0.00781 0.004724 -6.3e-05" quat="0.711394 0.701575 -0.0249149 -0.0330266" mass="2.92" diaginertia="0.00560661 0.00445055 0.00385068"/>
                    <joint name="r_hip_pitch" pos="0 0 0" axis="0 1 0" range="-3.14 2.5" damping="1" armature="0.1"/>
                    <body name="right_hip_roll_link" pos="0 0 0">
                        <inertial pos="0.004171 0.008576 -0.194509" quat="0.772469 0.0074063 0.0146079 0.634842" mass="4.962" diaginertia="0.0480229 0.0462788 0.00887409"/>
                        <joint name="r_hip_roll" pos="0 0 0" axis="1 0 0" range="-3.14 0.43" damping="1" armature="0.1"/>
                        <geom size="0.06 0.11" pos="0 0 -0.2" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                        <body name="right_knee_link" pos="0 0 -0.4">
                            <inertial pos="0.000179 -0.000121 -0.168936" quat="0.909021 0.00514003 0.0104983 0.416585" mass="3.839" diaginertia="0.0391044 0.038959 0.00501125"/>
                            <joint name="r_knee" pos="0 0 0" axis="0 1 0" range="-0.12 2.19" damping="1" armature="0.1"/>
                            <geom size="0.04 0.1" pos="0 0 -0.2" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                            <body name="right_ankle_pitch_link" pos="0 0 -0.4">
                                <inertial pos="-0.000294 0 -0.010794" quat="0.999984 0 -0.00574445 0" mass="0.102" diaginertia="2.39454e-05 2.1837e-05 1.34126e-05"/>
                                <joint name="r_ankle_pitch" pos="0 0 0" axis="0 1 0" range="-0.897334 0.523598" damping="1" armature="0.1"/>
                                <body name="r_foot" pos="0 0 -0.02">
                                    <inertial pos="0.029589 0 -0.015973" quat="0 0.725858 0 0.687845" mass="0.747" diaginertia="0.00359178 0.00343534 0.000640307"/>
                                    <joint name="r_ankle_roll" pos="0 0 0" axis="1 0 0" range="-0.261799 0.261799" damping="1" armature="0.1"/>
                                    <geom name="r_sole_geom" type="box" size="0.11 0.04 0.01" pos="0.03 0 -0.0368" mass="0" contype="1" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                    <site name="r_sole" pos="0.03 0 -0.04679999999999995" quat="1 -0 -0 -0" size="0.01"/>
                                </body>
                            </body>
                        </body>
                    </body>
                </body>
            </body>
            <body name="chest" pos="0 0 0">
                <inertial pos="0.000489 0.002797 0.20484" quat="0.999989 -0.00130808 -0.00282289 -0.00349105" mass="17.789" diaginertia="0.487315 0.409628 0.127837"/>
                <joint name="torso_yaw" pos="0 0 0" axis="0 0 1" range="-2.35 2.35" damping="1" armature="0.1"/>
                <geom size="0.08 0.15 0.18" pos="0 0 0.26" type="box" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                <geom size="0.1" pos="0 0 0.65" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                <body name="left_shoulder_pitch_link" pos="0 0.14806 0.42333" quat="0.991445 0.130526 0 0">
                    <inertial pos="0.003053 0.06042 -0.0059" quat="0.761799 0.645681 -0.0378496 -0.0363943" mass="1.327" diaginertia="0.000588757 0.00053309 0.000393023"/>
                    <joint name="left_shoulder_pitch_joint" pos="0 0 0" axis="0 1 0" range="-3.14 1.57" damping="1" armature="0.1"/>
                    <body name="left_shoulder_roll_link" pos="0.0342 0.061999 -0.0060011" quat="0.991445 -0.130526 0 0">
                        <inertial pos="-0.030932 -1e-06 -0.10609" quat="0.986055 0.000456937 0.166408 0.00213553" mass="1.393" diaginertia="0.00200869 0.00193464 0.000449847"/>
                        <joint name="left_shoulder_roll_joint" pos="0 0 0" axis="1 0 0" range="-0.38 3.4" damping="1" armature="0.1"/>
                        <geom size="0.04 0.07" pos="-0.03 0 -0.08" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                        <body name="left_shoulder_yaw_link" pos="-0.0342 0 -0.1456">
                            <inertial pos="0.004583 0.001128 -0.001128" quat="0.663644 -0.0108866 -0.0267235 0.747492" mass="1.505" diaginertia="0.00431782 0.00420697 0.000645658"/>
                            <joint name="left_shoulder_yaw_joint" pos="0 0 0" axis="0 0 1" range="-2.66 3.01" damping="1" armature="0.1"/>
                            <body name="left_elbow_link" pos="0.006 0.0329 -0.182">
                                <inertial pos="0.077092 -0.028751 -0.009714" quat="0.544921 0.610781 0.423352 0.388305" mass="0.691" diaginertia="0.000942091 0.000905273 0.00023025"/>
                                <joint name="left_elbow_joint" pos="0 0 0" axis="0 1 0" range="-0.95 3.18" damping="1" armature="0.1"/>
                                <geom size="0.035 0.05" pos="0.06 -0.03 0" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                <body name="left_wrist_roll_link" pos="0.121 -0.0329 -0.011">
                                    <inertial pos="0.035281 -0.00232 0.000337" quat="0.334998 0.622198 -0.240131 0.66557" mass="0.683" diaginertia="0.00034681 0.000328248 0.000294628"/>
                                    <joint name="left_wrist_roll_joint" pos="0 0 0" axis="1 0 0" range="-3.01 2.75" damping="1" armature="0.1"/>
                                    <body name="left_wrist_pitch_link" pos="0.087 0 0">
                                        <inertial pos="0.020395 3.6e-05 -0.002973" quat="0.915893 -0.228405 -0.327262 -0.0432527" mass="0.484" diaginertia="7.25675e-05 7.00325e-05 6.9381e-05"/>
                                        <joint name="left_wrist_pitch_joint" pos="0 0 0" axis="0 1 0" range="-0.4625 0.4625" damping="1" armature="0.1"/>
                                        <body name="left_wrist_yaw_link" pos="0.02 0 0">
                                            <inertial pos="0.027967 9.6e-05 0.000739" quat="0.704961 -0.0198461 -0.019614 0.708697" mass="0.124" diaginertia="0.000169999 0.000137463 8.46436e-05"/>
                                            <joint name="left_wrist_yaw_joint" pos="0 0 0" axis="0 0 1" range="-1.27 1.27" damping="1" armature="0.1"/>
                                        </body>
                                    </body>
                                </body>
                            </body>
                        </body>
                    </body>
                </body>
                <body name="right_shoulder_pitch_link" pos="0 -0.14806 0.42333" quat="0.991445 -0.130526 0 0">
                    <inertial pos="0.003053 -0.06042 -0.0059" quat="0.645681 0.761799 0.0363943 0.0378496" mass="1.327" diaginertia="0.000588757 0.00053309 0.000393023"/>
                    <joint name="right_shoulder_pitch_joint" pos="0 0 0" axis="0 1 0" range="-3.14 1.57" damping="1" armature="0.1"/>
                    <body name="right_shoulder_roll_link" pos="0.0342 -0.061999 -0.0060011" quat="0.991445 0.130526 0 0">
                        <inertial pos="-0.030932 1e-06 -0.10609" quat="0.986055 -0.000456937 0.166408 -0.00213553" mass="1.393" diaginertia="0.00200869 0.00193464 0.000449847"/>
                        <joint name="right_shoulder_roll_joint" pos="0 0 0" axis="1 0 0" range="-3.4 0.38" damping="1" armature="0.1"/>
                        <geom size="0.04 0.07" pos="-0.03 0 -0.08" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                        <body name="right_shoulder_yaw_link" pos="-0.0342 0 -0.1456">
                            <inertial pos="0.004583 -0.001128 -0.001128" quat="0.747492 -0.0267235 -0.0108866 0.663644" mass="1.505" diaginertia="0.00431782 0.00420697 0.000645658"/>
                            <joint name="right_shoulder_yaw_joint" pos="0 0 0" axis="0 0 1" range="-3.01 2.66" damping="1" armature="0.1"/>
                            <body name="right_elbow_link" pos="0.006 -0.0329 -0.182">
                                <inertial pos="0.077092 0.028751 -0.009714" quat="0.388305 0.423352 0.610781 0.544921" mass="0.691" diaginertia="0.000942091 0.000905273 0.00023025"/>
                                <joint name="right_elbow_joint" pos="0 0 0" axis="0 1 0" range="-0.95 3.18" damping="1" armature="0.1"/>
                                <geom size="0.035 0.05" pos="0.06 0.03 0" type="cylinder" contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"/>
                                <body name="right_wrist_roll_link" pos="0.121 0.0329 -0.011">
                                    <inertial pos="0.035281 0.00232 0.000337" quat="0.622198 0.334998 -0.66557 0.240131" mass="0.683" diaginertia="0.00034681 0.000328248 0.000294628"/>
                                    <joint name="right_wrist_roll_joint" pos="0 0 0" axis="1 0 0" range="-2.75 3.01" damping="1" armature="0.1"/>
                                    <body name="right_wrist_pitch_link" pos="0.087 0 0">
                                        <inertial pos="0.020395 -3.6e-05 -0.002973" quat="0.915893 0.228405 -0.327262 0.0432527" mass="0.484" diaginertia="7.25675e-05 7.00325e-05 6.9381e-05"/>
                                        <joint name="right_wrist_pitch_joint" pos="0 0 0" axis="0 1 0" range="-0.4625 0.4625" damping="1" armature="0.1"/>
                                        <body name="right_wrist_yaw_link" pos="0.02 0 0">
                                            <inertial pos="0.027967 -9.6e-05 0.000739" quat="0.708697 -0.019614 -0.0198461 0.704961" mass="0.124" diaginertia="0.000169999 0.000137463 8.46436e-05"/>
                                            <joint name="right_wrist_yaw_joint" pos="0 0 0" axis="0 0 1" range="-1.27 1.27" damping="1" armature="0.1"/>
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
        <general name="l_hip_yaw" joint="l_hip_yaw" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-0.43 0.43" forcelimited="true" forcerange="-200 200"/>
        <general name="l_hip_pitch" joint="l_hip_pitch" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-3.14 2.5" forcelimited="true" forcerange="-200 200"/>
        <general name="l_hip_roll" joint="l_hip_roll" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-0.43 3.14" forcelimited="true" forcerange="-200 200"/>
        <general name="l_knee" joint="l_knee" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-0.12 2.19" forcelimited="true" forcerange="-300 300"/>
        <general name="l_ankle_pitch" joint="l_ankle_pitch" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-0.897334 0.523598" forcelimited="true" forcerange="-60 60"/>
        <general name="l_ankle_roll" joint="l_ankle_roll" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-0.261799 0.261799" forcelimited="true" forcerange="-40 40"/>
        <general name="r_hip_yaw" joint="r_hip_yaw" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-0.43 0.43" forcelimited="true" forcerange="-200 200"/>
        <general name="r_hip_pitch" joint="r_hip_pitch" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-3.14 2.5" forcelimited="true" forcerange="-200 200"/>
        <general name="r_hip_roll" joint="r_hip_roll" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-3.14 0.43" forcelimited="true" forcerange="-200 200"/>
        <general name="r_knee" joint="r_knee" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-0.12 2.19" forcelimited="true" forcerange="-300 300"/>
        <general name="r_ankle_pitch" joint="r_ankle_pitch" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-0.897334 0.523598" forcelimited="true" forcerange="-60 60"/>
        <general name="r_ankle_roll" joint="r_ankle_roll" gainprm="6000" biastype="affine" biasprm="0 -6000 -60" ctrllimited="true" ctrlrange="-0.261799 0.261799" forcelimited="true" forcerange="-40 40"/>
        <general name="torso_yaw" joint="torso_yaw" gainprm="3000" biastype="affine" biasprm="0 -3000 -100" ctrllimited="true" ctrlrange="-2.35 2.35" forcelimited="true" forcerange="-200 200"/>
        <general name="left_shoulder_pitch_joint" joint="left_shoulder_pitch_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-3.14 1.57" forcelimited="true" forcerange="-40 40"/>
        <general name="left_shoulder_roll_joint" joint="left_shoulder_roll_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-0.38 3.4" forcelimited="true" forcerange="-40 40"/>
        <general name="left_shoulder_yaw_joint" joint="left_shoulder_yaw_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-2.66 3.01" forcelimited="true" forcerange="-18 18"/>
        <general name="left_elbow_joint" joint="left_elbow_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-0.95 3.18" forcelimited="true" forcerange="-18 18"/>
        <general name="left_wrist_roll_joint" joint="left_wrist_roll_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-3.01 2.75" forcelimited="true" forcerange="-19 19"/>
        <general name="left_wrist_pitch_joint" joint="left_wrist_pitch_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-0.4625 0.4625" forcelimited="true" forcerange="-19 19"/>
        <general name="left_wrist_yaw_joint" joint="left_wrist_yaw_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-1.27 1.27" forcelimited="true" forcerange="-19 19"/>
        <general name="right_shoulder_pitch_joint" joint="right_shoulder_pitch_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-3.14 1.57" forcelimited="true" forcerange="-40 40"/>
        <general name="right_shoulder_roll_joint" joint="right_shoulder_roll_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-3.4 0.38" forcelimited="true" forcerange="-40 40"/>
        <general name="right_shoulder_yaw_joint" joint="right_shoulder_yaw_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-3.01 2.66" forcelimited="true" forcerange="-18 18"/>
        <general name="right_elbow_joint" joint="right_elbow_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-0.95 3.18" forcelimited="true" forcerange="-18 18"/>
        <general name="right_wrist_roll_joint" joint="right_wrist_roll_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-2.75 3.01" forcelimited="true" forcerange="-19 19"/>
        <general name="right_wrist_pitch_joint" joint="right_wrist_pitch_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-0.4625 0.4625" forcelimited="true" forcerange="-19 19"/>
        <general name="right_wrist_yaw_joint" joint="right_wrist_yaw_joint" gainprm="200" biastype="affine" biasprm="0 -200 -5" ctrllimited="true" ctrlrange="-1.27 1.27" forcelimited="true" forcerange="-19 19"/>
    </actuator>
    <sensor>
        <gyro name="imu_gyro" site="imu"/>
        <accelerometer name="imu_acc" site="imu"/>
        <framequat name="imu_quat" objtype="site" objname="imu"/>
        <force name="l_foot_force" site="l_sole"/>
        <torque name="l_foot_torque" site="l_sole"/>
        <force name="r_foot_force" site="r_sole"/>
        <torque name="r_foot_torque" site="r_sole"/>
    </sensor>
    <keyframe>
        <key name="walk_ready" qpos="-0.02638418099849793 -0 0.9942606378873934 1 0 0 0 0 -0.29526890193706296 0 0.6 -0.304731098062937 0 0 -0.29526890193706296 0 0.6 -0.304731098062937 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0" ctrl="0 -0.29526890193706296 0 0.6 -0.304731098062937 0 0 -0.29526890193706296 0 0.6 -0.304731098062937 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"/>
    </keyframe>
</mujoco>
