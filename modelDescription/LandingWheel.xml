<?xml version="1.0" encoding="UTF-8"?>
<!--
  Source of LandingWheel.fmu's modelDescription.xml. crates/landing-wheel
  generates its variable table (value references, types, start values,
  capability flags) from this file, and the packaging step replaces the guid
  placeholder with a hash of the variable table, so the code and the XML cannot
  disagree.

  The wheel under a landing gear: its spin-up at touchdown, and the drag and
  side force it gives the airframe at the contact point. Axes: x forward along
  the wheel's heading, y across it, in the ground plane. Connect the gear's
  force -> verticalLoad and the airframe's contact-point velocity over the
  ground -> forwardSpeed, sideSpeed; dragForce and sideForce act on the airframe
  at the contact point (the strut is taken as rigid fore and aft and sideways).
  Neither force feeds back into the vertical loop, so the loop through the gear
  is not an algebraic loop.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="LandingWheel"
  guid="{@GUID@}"
  description="A landing wheel that spins up: spin omega (a state) under the drag F_x = mu_x(slip) F_z, I dw/dt = -F_x r - c_b omega, slip = (omega r - v_x)/max(|v_x|, v_eps); side force F_y = -mu_y(atan2(v_y, |v_x|)) F_z; both curves rise to frictionMax; no force with F_z &lt;= 0"
  author="fourbar-landing-gear developers"
  version="@VERSION@"
  generationTool="fourbar-landing-gear packaging (build.rs)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <!-- Two continuous states, the spin omega and the drag impulse (the integral of
       dragForce). In Co-Simulation the FMU integrates them itself over each step,
       by backward Euler in sub-steps chosen by the local error, the implicit
       equation solved in a bracket that ends at the lock: any step is stable, and
       the friction never carries the rim speed omega r past forwardSpeed. -->
  <ModelExchange
    modelIdentifier="LandingWheel"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="LandingWheel"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.s"><BaseUnit kg="1" m="1" s="-1"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="1/rad"><BaseUnit rad="-1"/></Unit>
    <Unit name="1"/>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Events (the wheel has none: it has no conditions and no event indicators)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusError" description="Errors: invalid parameters or inputs, a step that overflows, illegal call sequences, bad arguments"/>
    <Category name="logStatusFatal" description="Fatal errors: an internal failure (a caught panic); the instance is unusable"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logAll" description="Everything above"/>
  </LogCategories>

  <!-- With the inputs at their start values (a main wheel's share of 40 kg at
       20 m/s) the wheel spins up from rest: its slip is below 1 % at 61 ms. -->
  <DefaultExperiment startTime="0" stopTime="0.2" stepSize="1e-3"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="inertia" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Moment of inertia I_w of the wheel and tyre about the axle (must be positive: min is the least positive normal number, FMI having no exclusive bound)">
      <Real unit="kg.m2" min="2.2250738585072014e-308" start="4e-3"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="rollingRadius" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Rolling radius r_w: the rim speed is omega r_w (must be positive)">
      <Real unit="m" min="2.2250738585072014e-308" start="0.1"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="frictionMax" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Friction limit mu_max that both curves rise to and never exceed (0.8: FAR/CS 23.479(b), Appendix D; must be positive)">
      <Real unit="1" min="2.2250738585072014e-308" start="0.8"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="slipStiffness" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Slope of the drag curve at zero slip, d mu_x / d slip (the magic formula with C = 1: mu_x = mu_max B s / sqrt(1 + (B s)^2), B = slipStiffness / frictionMax; must be positive)">
      <Real unit="1" min="2.2250738585072014e-308" start="8"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="corneringStiffness" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Slope of the side curve at zero slip angle, d mu_y / d slipAngle (the same formula in the slip angle; must be positive)">
      <Real unit="1/rad" min="2.2250738585072014e-308" start="8"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="slipSpeedFloor" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Speed v_eps below which the slip is measured against v_eps instead of |forwardSpeed| (must be positive)">
      <Real unit="m/s" min="2.2250738585072014e-308" start="0.1"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="bearingDamping" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Viscous torque c_b omega of the bearing (0: a free bearing; in the air the spin then stays as it is)">
      <Real unit="N.m.s/rad" min="0" start="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="initialSpin" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="Spin at the start, forward positive (0: the wheel at rest at touchdown)">
      <Real unit="rad/s" min="0" start="0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="verticalLoad" valueReference="9" causality="input" variability="continuous" description="Vertical load F_z pressing the wheel on the ground (the gear's force); at or below 0 the wheel is in the air and gives no force">
      <Real unit="N" start="196.2"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="forwardSpeed" valueReference="10" causality="input" variability="continuous" description="Speed v_x of the contact patch over the ground along the wheel's heading (forward positive)">
      <Real unit="m/s" start="20"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="sideSpeed" valueReference="11" causality="input" variability="continuous" description="Speed v_y of the contact patch over the ground across the wheel's heading">
      <Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="omega" valueReference="12" causality="local" variability="continuous" initial="calculated" description="The spin, the first continuous state (starts at initialSpin)">
      <Real unit="rad/s" nominal="100"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="der(omega)" valueReference="13" causality="local" variability="continuous" initial="calculated" description="d omega/dt = -(dragForce rollingRadius + bearingDamping omega) / inertia">
      <Real unit="rad/s2" derivative="12"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="impulse" valueReference="14" causality="local" variability="continuous" initial="calculated" description="The drag impulse, the integral of dragForce since the start, the second continuous state (starts at 0)">
      <Real unit="N.s" nominal="1"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="der(impulse)" valueReference="15" causality="local" variability="continuous" initial="calculated" description="d impulse/dt = dragForce">
      <Real unit="N" derivative="14"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="dragForce" valueReference="16" causality="output" variability="continuous" initial="calculated" description="Drag F_x = mu_x(slip) verticalLoad on the airframe at the contact point, along the heading: negative (rearward) while the wheel is slower than the ground">
      <Real unit="N"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="sideForce" valueReference="17" causality="output" variability="continuous" initial="calculated" description="Side force F_y = -mu_y(slipAngle) verticalLoad on the airframe at the contact point, across the heading, against sideSpeed">
      <Real unit="N"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="spin" valueReference="18" causality="output" variability="continuous" initial="calculated" description="The wheel's spin omega, forward positive">
      <Real unit="rad/s"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="slip" valueReference="19" causality="output" variability="continuous" initial="calculated" description="Longitudinal slip (omega rollingRadius - forwardSpeed) / max(|forwardSpeed|, slipSpeedFloor): -1 for a wheel at rest on moving ground, 0 rolling">
      <Real unit="1"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="slipAngle" valueReference="20" causality="output" variability="continuous" initial="calculated" description="Slip angle atan2(sideSpeed, |forwardSpeed|), -90 to 90 deg">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="dragImpulse" valueReference="21" causality="output" variability="continuous" initial="calculated" description="Integral of dragForce since the start: its change over a communication step divided by the step is the step's mean drag, which holds the whole spin-up even where it is over within one step">
      <Real unit="N.s"/></ScalarVariable>
  </ModelVariables>

  <!-- Knowns of Outputs and Derivatives are the inputs verticalLoad (9),
       forwardSpeed (10), sideSpeed (11) and the states omega (12) and impulse (14);
       of InitialUnknowns, the parameters and inputs. slipSpeedFloor (6) counts
       where |forwardSpeed| is below it, bearingDamping (7) where the wheel spins. -->
  <ModelStructure>
    <Outputs>
      <Unknown index="16" dependencies="9 10 12" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="17" dependencies="9 10 11" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="18" dependencies="12" dependenciesKind="constant"/>
      <Unknown index="19" dependencies="10 12" dependenciesKind="dependent dependent"/>
      <Unknown index="20" dependencies="10 11" dependenciesKind="dependent dependent"/>
      <Unknown index="21" dependencies="14" dependenciesKind="constant"/>
    </Outputs>
    <Derivatives>
      <Unknown index="13" dependencies="9 10 12" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="15" dependencies="9 10 12" dependenciesKind="dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="12" dependencies="8"/>
      <Unknown index="13" dependencies="1 2 3 4 6 7 8 9 10"/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="2 3 4 6 8 9 10"/>
      <Unknown index="16" dependencies="2 3 4 6 8 9 10"/>
      <Unknown index="17" dependencies="3 5 9 10 11"/>
      <Unknown index="18" dependencies="8"/>
      <Unknown index="19" dependencies="2 6 8 10"/>
      <Unknown index="20" dependencies="10 11"/>
      <Unknown index="21" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
