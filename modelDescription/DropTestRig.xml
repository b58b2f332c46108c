<?xml version="1.0" encoding="UTF-8"?>
<!--
  Source of DropTestRig.fmu's modelDescription.xml. crates/drop-rig generates its
  variable table (value references, types, start values, capability flags) from
  this file, and the packaging step replaces the guid placeholder with a hash of
  the variable table, so the code and the XML cannot disagree.

  The rig is the smallest airframe for the stroke-driven gear: a rigid mass that
  moves vertically, the classic landing-gear drop test. With wheelMass = 0 (the
  default) the gear's wheel is massless on rigid ground; with wheelMass > 0 it is
  the two-mass drop test: the gear (strutOnly = true) is the strut between the
  mass (the carriage m1) and a wheel (m2) on a one-sided tyre; the carriage and
  the wheel together are the dropped weight (m1 + m2) g, and the lift device
  carries liftFactor times that weight, acting on the carriage. Connect stroke -> gear.stroke,
  strokeRate -> gear.strokeRate and gear.force -> gearForce. stroke and
  strokeRate depend on the states only (no direct feedthrough from gearForce),
  so the loop through the gear is not an algebraic loop.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="DropTestRig"
  guid="{@GUID@}"
  description="Drop-test rig: a rigid mass on the landing gear moving vertically, m dv/dt = gearForce - m g (1 - liftFactor), released at dropHeight with sinkSpeed; with wheelMass > 0 the gear is the strut between the mass and a wheel on a one-sided tyre (the two-mass drop test), and the lift liftFactor (mass + wheelMass) g acts on the mass"
  author="fourbar-landing-gear developers"
  version="@VERSION@"
  generationTool="fourbar-landing-gear packaging (build.rs)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <!-- Four continuous states, z and v of the mass, zWheel and vWheel of the wheel
       (constant and unused with wheelMass = 0). In Co-Simulation the FMU integrates
       them itself over each step: the mass exactly for a gear force that is constant
       or linear over the step (the input derivative of gearForce, when the master
       gives one), the wheel on its tyre by Runge-Kutta substeps under that force. -->
  <ModelExchange
    modelIdentifier="DropTestRig"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="DropTestRig"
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
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="1"/>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Events (the rig has none: it has no conditions and no event indicators)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusError" description="Errors: invalid parameters or inputs, a step that overflows, illegal call sequences, bad arguments"/>
    <Category name="logStatusFatal" description="Fatal errors: an internal failure (a caught panic); the instance is unusable"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logAll" description="Everything above"/>
  </LogCategories>

  <!-- A 40 kg drop at 2 m/s on the nominal undamped gear reaches its largest
       stroke, 70.6 mm, at 0.055 s and leaves the ground at 0.11 s. -->
  <DefaultExperiment startTime="0" stopTime="0.3" stepSize="1e-4"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="mass" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="The rigid mass on the gear; with wheelMass > 0 the carriage m1, dropped together with the wheel: for a unit's share W_g set mass = W_g / g - wheelMass (must be positive: min is the least positive normal number, FMI having no exclusive bound)">
      <Real unit="kg" min="2.2250738585072014e-308" start="40"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="g" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration (must be positive: min is the least positive normal number, FMI having no exclusive bound)">
      <Real unit="m/s2" min="2.2250738585072014e-308" start="9.81"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="liftFactor" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Fraction lambda of the dropped weight (mass + wheelMass) g that the lift device carries, 0 to 1, acting on the mass: without a wheel gravity acts on it as g (1 - lambda); with a wheel the lift is lambda (mass + wheelMass) g">
      <Real unit="1" min="0" max="1" start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="sinkSpeed" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Downward speed at t = 0: v(0) = -sinkSpeed (must not be negative)">
      <Real unit="m/s" min="0" start="2"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="dropHeight" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Height of the unloaded wheel's contact point above the ground at t = 0: z(0) = dropHeight (0: touchdown at t = 0; must not be negative)">
      <Real unit="m" min="0" start="0"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="gearForce" valueReference="6" causality="input" variability="continuous" description="Vertical force of the gear on the mass, up positive (the stroke-driven gear's output force)">
      <Real unit="N" start="0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="z" valueReference="7" causality="local" variability="continuous" initial="calculated" description="Height of the unloaded wheel's contact point above the ground (negative: the gear is compressed)">
      <Real unit="m" nominal="0.1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="der(z)" valueReference="8" causality="local" variability="continuous" initial="calculated" description="dz/dt = v">
      <Real unit="m/s" derivative="7"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="v" valueReference="9" causality="local" variability="continuous" initial="calculated" description="Vertical velocity dz/dt, up positive">
      <Real unit="m/s" nominal="1"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="der(v)" valueReference="10" causality="local" variability="continuous" initial="calculated" description="dv/dt = (gearForce + liftFactor (mass + wheelMass) g) / mass - g; gearForce / mass - g (1 - liftFactor) without a wheel">
      <Real unit="m/s2" derivative="9"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="stroke" valueReference="11" causality="output" variability="continuous" initial="calculated" description="Gear stroke -z, compression positive: connect to the gear's stroke">
      <Real unit="m"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="strokeRate" valueReference="12" causality="output" variability="continuous" initial="calculated" description="Stroke rate -v, compressing positive: connect to the gear's strokeRate">
      <Real unit="m/s"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="loadFactor" valueReference="13" causality="output" variability="continuous" initial="calculated" description="gearForce / (mass g): the gear force in weights">
      <Real unit="1"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="energy" valueReference="14" causality="output" variability="continuous" initial="calculated" description="Kinetic plus potential energy of the mass under the lift, mass v^2 / 2 + (mass g - liftFactor (mass + wheelMass) g) z, with a wheel plus the wheel's and the tyre's; with an undamped gear, it plus the gear's stored energy is constant">
      <Real unit="J"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="wheelMass" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Mass m2 of the wheel, tyre and axle under the strut, dropped with the mass (the dropped weight is (mass + wheelMass) g); 0 (default): the single-mass rig on a massless wheel. With wheelMass > 0 set the gear's strutOnly = true">
      <Real unit="kg" min="0" start="0"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="tyreStiffness" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Tyre stiffness k_t, one-sided: F_t = max(0, k_t d + c_t dd/dt) for the deflection d > 0 (must be positive with wheelMass > 0; unused without a wheel)">
      <Real unit="N/m" min="0" start="1.5e5"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="tyreDamping" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Tyre damping c_t">
      <Real unit="N.s/m" min="0" start="0"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="zWheel" valueReference="18" causality="local" variability="continuous" initial="calculated" description="Height of the wheel, 0 with the tyre just touching the ground (starts at dropHeight; 0 and unused with wheelMass = 0)">
      <Real unit="m" nominal="0.1"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="der(zWheel)" valueReference="19" causality="local" variability="continuous" initial="calculated" description="dzWheel/dt = vWheel (0 with wheelMass = 0)">
      <Real unit="m/s" derivative="18"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="vWheel" valueReference="20" causality="local" variability="continuous" initial="calculated" description="Vertical velocity of the wheel, up positive (starts at -sinkSpeed; 0 and unused with wheelMass = 0)">
      <Real unit="m/s" nominal="1"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="der(vWheel)" valueReference="21" causality="local" variability="continuous" initial="calculated" description="dvWheel/dt = (tyreForce - gearForce) / wheelMass - g (0 with wheelMass = 0)">
      <Real unit="m/s2" derivative="20"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="tyreForce" valueReference="22" causality="output" variability="continuous" initial="calculated" description="Ground reaction: the tyre force F_t with a wheel; without one, gearForce (the massless wheel on rigid ground)">
      <Real unit="N"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="tyreDeflection" valueReference="23" causality="output" variability="continuous" initial="calculated" description="Tyre deflection -zWheel (negative in the air; 0 without a wheel)">
      <Real unit="m"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="inertiaLoadFactor" valueReference="24" causality="output" variability="continuous" initial="calculated" description="The regulations' limit inertia load factor with the lift applied mechanically (FAR/CS 23.725), the mass's deceleration in g plus 1: n = (gearForce + liftFactor (mass + wheelMass) g) / (mass g), which is gearForce / (mass g) + liftFactor without a wheel">
      <Real unit="1"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="groundLoadFactor" valueReference="25" causality="output" variability="continuous" initial="calculated" description="The ground reaction in dropped weights, tyreForce / ((mass + wheelMass) g); gearForce / (mass g) without a wheel">
      <Real unit="1"/></ScalarVariable>
  </ModelVariables>

  <!-- Knowns of Outputs and Derivatives are the input gearForce (6) and the states
       z (7), v (9), zWheel (18) and vWheel (20); of InitialUnknowns, the parameters
       and gearForce. Each list is the union of the two modes (without a wheel and
       with one). -->
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies="7 18" dependenciesKind="constant constant"/>
      <Unknown index="12" dependencies="9 20" dependenciesKind="constant constant"/>
      <Unknown index="13" dependencies="6" dependenciesKind="fixed"/>
      <Unknown index="14" dependencies="7 9 18 20" dependenciesKind="fixed dependent dependent dependent"/>
      <Unknown index="22" dependencies="6 18 20" dependenciesKind="constant dependent dependent"/>
      <Unknown index="23" dependencies="18" dependenciesKind="constant"/>
      <Unknown index="24" dependencies="6" dependenciesKind="fixed"/>
      <Unknown index="25" dependencies="6 18 20" dependenciesKind="fixed dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="8" dependencies="9" dependenciesKind="constant"/>
      <Unknown index="10" dependencies="6" dependenciesKind="fixed"/>
      <Unknown index="19" dependencies="20" dependenciesKind="constant"/>
      <Unknown index="21" dependencies="6 18 20" dependenciesKind="fixed dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="7" dependencies="5"/>
      <Unknown index="8" dependencies="4"/>
      <Unknown index="9" dependencies="4"/>
      <Unknown index="10" dependencies="1 2 3 6 15"/>
      <Unknown index="11" dependencies="5"/>
      <Unknown index="12" dependencies="4"/>
      <Unknown index="13" dependencies="1 2 6"/>
      <Unknown index="14" dependencies="1 2 3 4 5 15"/>
      <Unknown index="18" dependencies="5"/>
      <Unknown index="19" dependencies="4"/>
      <Unknown index="20" dependencies="4"/>
      <Unknown index="21" dependencies="2 6 15"/>
      <Unknown index="22" dependencies="6"/>
      <Unknown index="23" dependencies="5"/>
      <Unknown index="24" dependencies="1 2 3 6 15"/>
      <Unknown index="25" dependencies="1 2 6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
