<?xml version="1.0"?>
<fdm_config name="fourbar_uav" version="2.0" release="ALPHA">
  <fileheader>
    <author>fourbar-landing-gear</author>
    <filecreationdate>2026-12-22</filecreationdate>
    <version>1</version>
    <description>A 90 kg fixed-wing UAV on a tricycle gear whose two main units are the paper's
      four-bar gear (40 kg each) and whose nose unit carries 10 kg: the default aircraft of
      `fourbar land`.</description>
    <reference refID="Beard2012" author="R. W. Beard, T. W. McLain"
      title="Small Unmanned Aircraft: Theory and Practice, Princeton University Press, 2012,
      Appendix E (the Aerosonde's non-dimensional coefficients)" date="2012"/>
    <note>
      Aerodynamics: the Aerosonde's non-dimensional stability and control derivatives of
      Beard and McLain (2012), Appendix E, on this aircraft's own geometry (wing area 2.4 m2,
      span 5.0 m, mean chord 0.48 m): CL0 = 0.28, CLalpha = 3.45 /rad, CLdelta_e = -0.36,
      CDp = 0.0437 with the induced drag (CL0 + CLalpha alpha)^2/(pi e AR), e = 0.9,
      Cm0 = -0.02338, Cmalpha = -0.38, Cmq = -3.6, Cmdelta_e = -0.5, CYbeta = -0.98,
      CYdelta_r = -0.17, Clbeta = -0.12, Clp = -0.26, Clr = 0.14, Cldelta_a = 0.08,
      Cldelta_r = 0.105, Cnbeta = 0.25, Cnp = 0.022, Cnr = -0.35, Cndelta_a = 0.06,
      Cndelta_r = -0.032. The lift is the book's linear part: valid below the stall (the
      landings stay under 15 deg of angle of attack).
      Inertias: the Aerosonde's (0.8244, 1.135, 1.759 kg m2 at 13.5 kg, span 2.8956 m)
      scaled by mass and span squared.
      Gear: the BOGEY contacts are where the gear units' contact points are at zero stroke
      (fourbar land replaces them by the four-bar units); their springs here are JSBSim's own
      linear stand-in for the units' static stiffness, so that the file flies and sits on its
      own in any JSBSim tool. The nose unit carries W (x_M - x_cg)/(x_M - x_N) = 90 kg x 8/72
      = 10 kg. No engine: the landings are glides.
    </note>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 2.4 </wingarea>
    <wingspan unit="M"> 5.0 </wingspan>
    <chord unit="M"> 0.48 </chord>
    <htailarea unit="M2"> 0.45 </htailarea>
    <htailarm unit="M"> 2.3 </htailarm>
    <vtailarea unit="M2"> 0.25 </vtailarea>
    <vtailarm unit="M"> 2.3 </vtailarm>
    <location name="AERORP" unit="IN"> <x> 50 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="EYEPOINT" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="VRP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="KG*M2"> 16.3 </ixx>
    <iyy unit="KG*M2"> 22.5 </iyy>
    <izz unit="KG*M2"> 34.8 </izz>
    <ixz unit="KG*M2"> 0 </ixz>
    <emptywt unit="KG"> 90 </emptywt>
    <location name="CG" unit="IN"> <x> 50 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>

  <ground_reactions>
    <contact type="BOGEY" name="NOSE">
      <location unit="IN"> <x> -14 </x> <y> 0 </y> <z> -30 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="N/M"> 12500 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 400 </damping_coeff>
      <max_steer unit="DEG"> 0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable>0</retractable>
    </contact>
    <contact type="BOGEY" name="LEFT_MAIN">
      <location unit="IN"> <x> 58 </x> <y> -30 </y> <z> -30 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="N/M"> 50000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 1600 </damping_coeff>
      <max_steer unit="DEG"> 0 </max_steer>
      <brake_group> LEFT </brake_group>
      <retractable>0</retractable>
    </contact>
    <contact type="BOGEY" name="RIGHT_MAIN">
      <location unit="IN"> <x> 58 </x> <y> 30 </y> <z> -30 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="N/M"> 50000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 1600 </damping_coeff>
      <max_steer unit="DEG"> 0 </max_steer>
      <brake_group> RIGHT </brake_group>
      <retractable>0</retractable>
    </contact>
    <contact type="STRUCTURE" name="NOSE_SKID">
      <location unit="IN"> <x> -20 </x> <y> 0 </y> <z> -8 </z> </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 200000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 5000 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="TAIL_SKID">
      <location unit="IN"> <x> 150 </x> <y> 0 </y> <z> -10 </z> </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 200000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 5000 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="LEFT_TIP">
      <location unit="IN"> <x> 50 </x> <y> -98 </y> <z> 0 </z> </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 200000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 5000 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="RIGHT_TIP">
      <location unit="IN"> <x> 50 </x> <y> 98 </y> <z> 0 </z> </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 200000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 5000 </damping_coeff>
    </contact>
  </ground_reactions>

  <flight_control name="FCS: fourbar_uav">
    <channel name="Pitch">
      <aerosurface_scale name="fcs/elevator-control">
        <input>fcs/elevator-cmd-norm</input>
        <range> <min> -0.35 </min> <max> 0.35 </max> </range>
        <output>fcs/elevator-pos-rad</output>
      </aerosurface_scale>
    </channel>
    <channel name="Roll">
      <aerosurface_scale name="fcs/aileron-control">
        <input>fcs/aileron-cmd-norm</input>
        <range> <min> -0.35 </min> <max> 0.35 </max> </range>
        <output>fcs/left-aileron-pos-rad</output>
      </aerosurface_scale>
    </channel>
    <channel name="Yaw">
      <aerosurface_scale name="fcs/rudder-control">
        <input>fcs/rudder-cmd-norm</input>
        <range> <min> -0.35 </min> <max> 0.35 </max> </range>
        <output>fcs/rudder-pos-rad</output>
      </aerosurface_scale>
    </channel>
  </flight_control>

  <aerodynamics>
    <function name="aero/function/cl-wing-body">
      <description>CL0 + CLalpha alpha, the linear lift of Beard and McLain (2012), App. E</description>
      <sum>
        <value> 0.28 </value>
        <product> <value> 3.45 </value> <property>aero/alpha-rad</property> </product>
      </sum>
    </function>

    <axis name="DRAG">
      <function name="aero/force/drag_parasite">
        <description>CDp qbar S</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <value> 0.0437 </value>
        </product>
      </function>
      <function name="aero/force/drag_induced">
        <description>(CL0 + CLalpha alpha)^2/(pi e AR) qbar S, e = 0.9, AR = b^2/S = 10.42</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>aero/function/cl-wing-body</property>
          <property>aero/function/cl-wing-body</property>
          <value> 0.033944 </value>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/force/side_beta">
        <description>CYbeta beta qbar S</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>aero/beta-rad</property> <value> -0.98 </value>
        </product>
      </function>
      <function name="aero/force/side_rudder">
        <description>CYdelta_r delta_r qbar S</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>fcs/rudder-pos-rad</property> <value> -0.17 </value>
        </product>
      </function>
    </axis>

    <axis name="LIFT">
      <function name="aero/force/lift_alpha">
        <description>(CL0 + CLalpha alpha) qbar S</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>aero/function/cl-wing-body</property>
        </product>
      </function>
      <function name="aero/force/lift_elevator">
        <description>CLdelta_e delta_e qbar S</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>fcs/elevator-pos-rad</property> <value> -0.36 </value>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/moment/roll_beta">
        <description>Clbeta beta qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>aero/beta-rad</property>
          <value> -0.12 </value>
        </product>
      </function>
      <function name="aero/moment/roll_damp">
        <description>Clp p b/(2V) qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property> <value> -0.26 </value>
        </product>
      </function>
      <function name="aero/moment/roll_yaw_rate">
        <description>Clr r b/(2V) qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property> <value> 0.14 </value>
        </product>
      </function>
      <function name="aero/moment/roll_aileron">
        <description>Cldelta_a delta_a qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>fcs/left-aileron-pos-rad</property>
          <value> 0.08 </value>
        </product>
      </function>
      <function name="aero/moment/roll_rudder">
        <description>Cldelta_r delta_r qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>fcs/rudder-pos-rad</property>
          <value> 0.105 </value>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/moment/pitch_zero">
        <description>Cm0 qbar S c</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property> <value> -0.02338 </value>
        </product>
      </function>
      <function name="aero/moment/pitch_alpha">
        <description>Cmalpha alpha qbar S c</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property> <property>aero/alpha-rad</property>
          <value> -0.38 </value>
        </product>
      </function>
      <function name="aero/moment/pitch_damp">
        <description>Cmq q c/(2V) qbar S c</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property> <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property> <value> -3.6 </value>
        </product>
      </function>
      <function name="aero/moment/pitch_elevator">
        <description>Cmdelta_e delta_e qbar S c</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property> <property>fcs/elevator-pos-rad</property>
          <value> -0.5 </value>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/moment/yaw_beta">
        <description>Cnbeta beta qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>aero/beta-rad</property>
          <value> 0.25 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_roll_rate">
        <description>Cnp p b/(2V) qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property> <value> 0.022 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_damp">
        <description>Cnr r b/(2V) qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property> <value> -0.35 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_aileron">
        <description>Cndelta_a delta_a qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>fcs/left-aileron-pos-rad</property>
          <value> 0.06 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_rudder">
        <description>Cndelta_r delta_r qbar S b</description>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property> <property>fcs/rudder-pos-rad</property>
          <value> -0.032 </value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
