<mujoco model="erector">
  <compiler angle="radian"/>

  <option timestep="0.001"/>

  <worldbody>
    <geom size="0.05" pos="1.34726 -1.425 2.01631" contype="0" condim="1"/>
    <geom size="0.05" pos="2.01631 -1.425 1.34726" contype="0" condim="1"/>
    <geom size="0.05" pos="2.3784 -1.425 0.473094" contype="0" condim="1"/>
    <geom size="0.05" pos="2.3784 -1.425 -0.473094" contype="0" condim="1"/>
    <geom size="0.05" pos="2.01631 -1.425 -1.34726" contype="0" condim="1"/>
    <geom size="0.05" pos="1.34726 -1.425 -2.01631" contype="0" condim="1"/>
    <geom size="0.05" pos="0.473094 -1.425 -2.3784" contype="0" condim="1"/>
    <geom size="0.05" pos="-0.473094 -1.425 -2.3784" contype="0" condim="1"/>
    <geom size="0.05" pos="-1.34726 -1.425 -2.01631" contype="0" condim="1"/>
    <geom size="0.05" pos="-2.01631 -1.425 -1.34726" contype="0" condim="1"/>
    <geom size="0.05" pos="-2.3784 -1.425 -0.473094" contype="0" condim="1"/>
    <geom size="0.05" pos="-2.3784 -1.425 0.473094" contype="0" condim="1"/>
    <geom size="0.05" pos="-2.01631 -1.425 1.34726" contype="0" condim="1"/>
    <geom size="0.05" pos="-1.34726 -1.425 2.01631" contype="0" condim="1"/>
    <geom size="0.3 0.3 0.3" pos="0 -0.5 0" type="box" conaffinity="0" condim="1"/>
    <geom size="0.9 0.25" pos="0 -0.5 0" quat="0.707107 0.707107 0 0" type="cylinder" conaffinity="0" condim="1"/>
    <body name="arm1" pos="-0.5 -0.5 0.3">
      <inertial pos="0.462065 0 0.525829" quat="0.661662 0.249407 0.249407 0.661662" mass="600" diaginertia="109.806 105.235 19.0405"/>
      <joint name="q1_shoulder" range="-0.8 0.8" actuatorfrcrange="-80000 80000" damping="300" axis="0 1 0"/>
      <geom size="0.7 0.15 0.2" pos="0.462065 0 0.525829" quat="0.911069 0 -0.412255 0" type="box" conaffinity="0" condim="1"/>
      <body name="arm2" pos="0.924129 0 1.05166">
        <inertial pos="-0.212065 0 0.507473" quat="0.693303 -0.139034 -0.139034 0.693303" mass="400" diaginertia="46.0589 43.5196 8.91179"/>
        <joint name="q2_elbow" range="-1 1" actuatorfrcrange="-50000 50000" damping="200" axis="0 1 0"/>
        <geom size="0.55 0.125 0.175" pos="-0.212065 0 0.507473" quat="0.554269 0 -0.832338 0" type="box" conaffinity="0" condim="1"/>
        <body name="slide" pos="-0.424129 0 1.01495">
          <inertial pos="0 0 -0.55" quat="0.5 0.5 -0.5 0.5" mass="250" diaginertia="33.3333 31.875 5.20833"/>
          <joint name="q3_slide" type="slide" range="-0.3 0.6" actuatorfrcrange="-30000 30000" damping="800" axis="0 1 0"/>
          <geom size="0.2 0.6 0.15" pos="0 0 -0.55" type="box" conaffinity="0" condim="1"/>
          <body name="head_roll">
            <inertial pos="0 0 -0.4" quat="0.5 0.5 -0.5 0.5" mass="150" diaginertia="7.625 5.625 4.25"/>
            <joint name="q4_roll" range="-0.5 0.5" actuatorfrcrange="-20000 20000" damping="100" axis="0 1 0"/>
            <geom size="0.25 0.3 0.15" pos="0 0 -0.4" type="box" conaffinity="0" condim="1"/>
            <body name="head_pitch">
              <inertial pos="0 0 -0.3" quat="0.5 0.5 -0.5 0.5" mass="120" diaginertia="5 3.125 3.125"/>
              <joint name="q5_pitch" range="-0.3 0.3" actuatorfrcrange="-20000 20000" damping="100" axis="1 0 0"/>
              <geom size="0.25 0.25 0.125" pos="0 0 -0.3" type="box" conaffinity="0" condim="1"/>
              <body name="head_yaw">
                <inertial pos="0 0 -0.022" quat="0 0.707107 0 0.707107" mass="1325" diaginertia="441.656 352.309 113.6"/>
                <joint name="q6_yaw" range="-0.3 0.3" actuatorfrcrange="-20000 20000" damping="100"/>
                <geom size="0.3 0.2 0.1" pos="0 0 -0.25" type="box" conaffinity="0" condim="1"/>
                <frame pos="0 0 -0.166" quat="0.707107 0 -0.707107 0">
                  <frame pos="0.166 0 0">
                    <geom name="seg0" size="0.075 0.5 0.116481" pos="-0.0771879 0 -0.7995" quat="0.985923 0 0.167199 0" type="box" conaffinity="0" condim="1" mass="0"/>
                    <geom name="seg1" size="0.075 0.5 0.116481" pos="-0.0110993 0 -0.576388" quat="0.99281 0 0.119704 0" type="box" conaffinity="0" condim="1" mass="0"/>
                    <geom name="seg2" size="0.075 0.5 0.116481" pos="0.0333008 0 -0.34797" quat="0.997409 0 0.0719327 0" type="box" conaffinity="0" condim="1" mass="0"/>
                    <geom name="seg3" size="0.075 0.5 0.116481" pos="0.0556035 0 -0.116347" quat="0.999712 0 0.023996 0" type="box" conaffinity="0" condim="1" mass="0"/>
                    <geom name="seg4" size="0.075 0.5 0.116481" pos="0.0556035 0 0.116347" quat="0.999712 0 -0.023996 0" type="box" conaffinity="0" condim="1" mass="0"/>
                    <geom name="seg5" size="0.075 0.5 0.116481" pos="0.0333008 0 0.34797" quat="0.997409 0 -0.0719327 0" type="box" conaffinity="0" condim="1" mass="0"/>
                    <geom name="seg6" size="0.075 0.5 0.116481" pos="-0.0110993 0 0.576388" quat="0.99281 0 -0.119704 0" type="box" conaffinity="0" condim="1" mass="0"/>
                    <geom name="seg7" size="0.075 0.5 0.116481" pos="-0.0771879 0 0.7995" quat="0.985923 0 -0.167199 0" type="box" conaffinity="0" condim="1" mass="0"/>
                  </frame>
                </frame>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="ring" pos="0 0.296865 0" quat="0.999688 0 0 0.0249974">
      <joint name="ring_mount" type="slide" stiffness="1000000" damping="10000" axis="0 1 0"/>
      <geom name="ring_face" size="1.5 0.5 0.075" pos="0 0.5 2.425" type="box" contype="0" condim="1" mass="5"/>
    </body>
    <body name="tip0" pos="0.473094 -1.425 2.3784">
      <joint name="tip0" type="slide" range="0 1" axis="0 1 0" limited="true"/>
      <geom size="0.05" contype="0" condim="1" mass="20"/>
    </body>
    <body name="tip15" pos="-0.473094 -1.425 2.3784">
      <joint name="tip15" type="slide" range="0 1" axis="0 1 0" limited="true"/>
      <geom size="0.05" contype="0" condim="1" mass="20"/>
    </body>
  </worldbody>

  <actuator>
    <general name="tip0" joint="tip0" forcelimited="true" forcerange="-700 700" input="pos" biastype="affine" gainprm="20000000" biasprm="0 -20000000 -20000"/>
    <general name="tip15" joint="tip15" forcelimited="true" forcerange="-700 700" input="pos" biastype="affine" gainprm="20000000" biasprm="0 -20000000 -20000"/>
    <general name="q1_shoulder" joint="q1_shoulder" input="pos" biastype="affine" gainprm="1.49702e+07" biasprm="0 -1.49702e+07 -748510"/>
    <general name="q2_elbow" joint="q2_elbow" input="pos" biastype="affine" gainprm="3.74771e+06" biasprm="0 -3.74771e+06 -187385"/>
    <general name="q3_slide" joint="q3_slide" input="pos" biastype="affine" gainprm="2952000" biasprm="0 -2952000 -147600"/>
    <general name="q4_roll" joint="q4_roll" input="pos" biastype="affine" gainprm="632200" biasprm="0 -632200 -31610"/>
    <general name="q5_pitch" joint="q5_pitch" input="pos" biastype="affine" gainprm="205066" biasprm="0 -205066 -10253.3"/>
    <general name="q6_yaw" joint="q6_yaw" input="pos" biastype="affine" gainprm="706650" biasprm="0 -706650 -35332.5"/>
  </actuator>
</mujoco>
