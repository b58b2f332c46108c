<?xml version="1.0" encoding="UTF-8"?>
<!--
  Source of the stroke-driven FMU's modelDescription.xml. crates/gear-stroke
  generates its variable table (value references, types, start values,
  capability flags) from this file, and the packaging step replaces the guid
  placeholder with a hash of the variable table, so the code and the XML
  cannot disagree.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="FourBarLandingGearStroke"
  guid="{@GUID@}"
  description="The four-bar UAV landing gear of Son, Adipta and Bur (Int. J. Technology 10(8), 2019) as a force element for an airframe model: the stroke and its rate go in, the vertical force, its partial derivatives and the linkage configuration come out, in closed form; with a viscous or orifice damper on the spring axis (stiffer on rebound by a factor) and a stop beyond the end of travel"
  author="fourbar-landing-gear developers"
  version="@VERSION@"
  generationTool="fourbar-landing-gear packaging (build.rs)"
  variableNamingConvention="flat"
  numberOfEventIndicators="4">

  <!-- No continuous states: the outputs are algebraic in the inputs. The four
       event indicators are stroke, stroke - strokeAtCapacity (snapThrough; -1
       for a gear without a peak), stroke - travel (bottomed) and the linkage's
       force W (N, lift-off of the massless wheel where a damper pulls on
       rebound): the last three are positive exactly when their flag is set,
       and contact is set exactly when the first and the fourth are (strutOnly
       = false). -->
  <ModelExchange
    modelIdentifier="FourBarLandingGearStroke"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="FourBarLandingGearStroke"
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
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="N.s2/m2"><BaseUnit kg="1" m="-1"/></Unit>
    <Unit name="1"/>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="ForceLaw" description="Which load law relates the spring tension to the vertical load">
      <Enumeration>
        <Item name="exact" value="1" description="Virtual work: W = T h / (3 L), h = |EF| (default)"/>
        <Item name="paper" value="2" description="The paper's eq. 8: W = T a sin(alpha) / (2 L), half the exact load for b = 1.5 a"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="DamperLaw" description="How the damper force along the spring axis DB follows the spring's rate dL/dt">
      <Enumeration>
        <Item name="linear" value="1" description="Viscous: c_d dL/dt (default)"/>
        <Item name="orifice" value="2" description="Orifice (NACA Report 1154): c_q dL/dt |dL/dt|"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Where a contact, snap-through or bottoming episode begins and where it ends (one message each; contact is an ordinary event, logged with status fmi2OK; where a snap-through or bottoming begins, a limit the user must see, the message has warning status; every call still returns fmi2OK)"/>
    <Category name="logStatusWarning" description="Warnings of the FMI layer (e.g. an unknown log category); the physics never warns: contact, snapThrough and bottomed are flags"/>
    <Category name="logStatusError" description="Errors: invalid parameters or inputs, illegal call sequences, bad arguments, unbounded derivatives"/>
    <Category name="logStatusFatal" description="Fatal errors: an internal failure (a caught panic); the instance is unusable"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logAll" description="Everything above"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>

  <VendorAnnotations>
    <Tool name="fourbar-landing-gear">
      <!-- FMI 3.0 only (the FMI 2.0 render drops this Tool): the event indicators
           as FMI 3.0 variables, in the order of fmi3GetEventIndicators; value
           references, also in dependencies, are apart from the variables'. Each
           is moved by the flag hysteresis toward the side its flag flips to. -->
      <EventIndicator name="contactIndicator" valueReference="101" unit="m" dependencies="8" dependenciesKind="dependent" description="Event indicator of contact: stroke; positive exactly while contact is set"/>
      <EventIndicator name="snapThroughIndicator" valueReference="102" unit="m" dependencies="8" dependenciesKind="dependent" description="Event indicator of snapThrough: stroke - strokeAtCapacity (-1 for a gear without a peak); positive exactly while snapThrough is set"/>
      <EventIndicator name="bottomedIndicator" valueReference="103" unit="m" dependencies="8" dependenciesKind="dependent" description="Event indicator of bottomed: stroke - travel; positive exactly while bottomed is set"/>
      <EventIndicator name="liftOffIndicator" valueReference="104" unit="N" dependencies="8 9" dependenciesKind="dependent dependent" description="Event indicator of the massless wheel's lift-off: the linkage's force W (its damper term too); contact is set exactly while it and contactIndicator are positive (strutOnly = false)"/>
    </Tool>
  </VendorAnnotations>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="a" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Length of links DE and BF (must be positive: min is the least positive normal number, FMI having no exclusive bound)">
      <Real unit="m" min="2.2250738585072014e-308" start="0.2"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="b" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Length of links BC and AD (must exceed a/2, so positive: min is the least positive normal number, FMI having no exclusive bound)">
      <Real unit="m" min="2.2250738585072014e-308" start="0.3"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="L0" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Free length of the coil spring DB (at least b - a/2, less than b + a/2 so that the gear has some travel)">
      <Real unit="m" min="2.2250738585072014e-308" start="0.24"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="k_s" valueReference="4" causality="parameter" variability="tunable" initial="exact" description="Spring constant of the coil spring (must be positive: min is the least positive normal number, FMI having no exclusive bound)">
      <Real unit="N/m" min="2.2250738585072014e-308" start="100000"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="c_d" valueReference="5" causality="parameter" variability="tunable" initial="exact" description="Viscous damper on the spring axis DB (coil-over, damperLaw 1): damper force c_d dL/dt along DB in compression, reboundFactor times that in extension; 0 (default): no damper, as in the paper">
      <Real unit="N.s/m" min="0" start="0"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="k_stop" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Stiffness of the stop beyond the end of travel: the force grows by k_stop (stroke - travel) on it (must be positive: min is the least positive normal number, FMI having no exclusive bound). With the airframe mass m it sets the period 2 pi sqrt(m / k_stop) that a coupled master's communication step must resolve, so it is fixed for a run">
      <Real unit="N/m" min="2.2250738585072014e-308" start="1e7"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="forceLaw" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Load law: 1 exact (virtual work, default), 2 the paper's eq. 8 (half the exact load for b = 1.5 a)">
      <Enumeration declaredType="ForceLaw" start="1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="stroke" valueReference="8" causality="input" variability="continuous" description="Stroke of the gear, compression positive: the unloaded height minus the law's height (|EF| for forceLaw 1, X_m for forceLaw 2); 0 or less: the wheel is off the ground">
      <Real unit="m" start="0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="strokeRate" valueReference="9" causality="input" variability="continuous" description="Rate of the stroke, compression positive (drives the damper)">
      <Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="force" valueReference="10" causality="output" variability="continuous" initial="calculated" description="Vertical force of the gear on the airframe, up positive: max(0, W), the ground pushes and never pulls; the spring, the damper and, beyond the travel, the stop. With strutOnly: the strut force, two-sided (W, negative where the damper resists a fast extension), k_stop stroke below stroke = 0">
      <Real unit="N"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="stiffness" valueReference="11" causality="output" variability="continuous" initial="calculated" description="d force / d stroke at the current stroke and rate: negative past the snap-through peak, k_stop on the stop, 0 off the ground">
      <Real unit="N/m"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="damping" valueReference="12" causality="output" variability="continuous" initial="calculated" description="d force / d strokeRate while the ground pushes: c_d (dL/d stroke) (dW/dT), which is c_d (dL/d stroke)^2 under the exact law, or for the orifice law 2 c_q |dL/dt| (dL/d stroke) (dW/dT) (2 c_q G^3 |strokeRate| under the exact law), reboundFactor times that where strokeRate &lt; 0; 0 off the ground, at lift-off and on the stop">
      <Real unit="N.s/m"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="alpha" valueReference="13" causality="output" variability="continuous" initial="calculated" description="Angle of links DE and BF to the horizontal (the unloaded angle off the ground, 0 on the stop)">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="beta" valueReference="14" causality="output" variability="continuous" initial="calculated" description="Angle of links BC and AD: 180 deg - alpha">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="theta3" valueReference="15" causality="output" variability="continuous" initial="calculated" description="Inclination of the spring DB: alpha - theta4 (eq. 5)">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="theta4" valueReference="16" causality="output" variability="continuous" initial="calculated" description="Angle DBC between the spring and link BC (eq. 4)">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="height" valueReference="17" causality="output" variability="continuous" initial="calculated" description="The law's height: the pin distance |EF| (forceLaw 1) or X_m of eq. 6 (forceLaw 2); unloaded height - stroke inside the travel">
      <Real unit="m"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="springLength" valueReference="18" causality="output" variability="continuous" initial="calculated" description="Spring length L = |DB| (eq. 2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="springForce" valueReference="19" causality="output" variability="continuous" initial="calculated" description="Spring tension k_s (L - L0)">
      <Real unit="N"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="damperForce" valueReference="20" causality="output" variability="continuous" initial="calculated" description="Damper force along DB, tension positive: c_d dL/dt (damperLaw 1) or c_q dL/dt |dL/dt| (damperLaw 2), times reboundFactor where dL/dt &lt; 0 (0 off the ground and on the stop)">
      <Real unit="N"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="contact" valueReference="21" causality="output" variability="discrete" initial="calculated" description="True while the wheel touches the ground: stroke > 0 and the linkage pushes, W > 0 (a damper pulling on rebound lifts the massless wheel off); with strutOnly: the force is not 0. In Model Exchange it changes only at events">
      <Boolean/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="snapThrough" valueReference="22" causality="output" variability="discrete" initial="calculated" description="True past the snap-through peak, stroke > strokeAtCapacity: the force falls as the stroke grows; never set on a gear without an interior peak">
      <Boolean/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="bottomed" valueReference="23" causality="output" variability="discrete" initial="calculated" description="True beyond the end of travel, stroke > travel: the linkage is frozen with the links flat and the stop carries the rest">
      <Boolean/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="capacity" valueReference="24" causality="calculatedParameter" variability="tunable" initial="calculated" description="Load capacity: the largest static force (c_d = 0) over the travel, at the snap-through peak, or at the end of travel for a gear without a peak">
      <Real unit="N"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="strokeAtCapacity" valueReference="25" causality="calculatedParameter" variability="fixed" initial="calculated" description="Stroke of the capacity: the snap-through peak, or the travel for a gear without a peak">
      <Real unit="m"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="travel" valueReference="26" causality="calculatedParameter" variability="fixed" initial="calculated" description="Stroke at the end of travel, where the links lie flat (alpha = 0): unloaded height - |3a/2 - b| (forceLaw 1), X_m unloaded (forceLaw 2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="strutOnly" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="false: the gear on a massless wheel on rigid ground (force = max(0, W)). true: the strut between the airframe and a wheel that the airframe model carries (DropTestRig with wheelMass > 0): two-sided, W inside the travel, the top-out stop k_stop stroke below stroke = 0, contact = force != 0. With a rig or airframe without a wheel of its own, true would pull an airborne mass down">
      <Boolean start="false"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="damperLaw" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="Damper law on the spring axis DB: 1 linear, c_d dL/dt (default); 2 orifice, c_q dL/dt |dL/dt| (NACA Report 1154). The other law's coefficient is not used">
      <Enumeration declaredType="DamperLaw" start="1"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="c_q" valueReference="41" causality="parameter" variability="tunable" initial="exact" description="Orifice damper coefficient in compression (damperLaw 2): damper force c_q dL/dt |dL/dt| along DB; 0 (default): no damper">
      <Real unit="N.s2/m2" min="0" start="0"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="reboundFactor" valueReference="42" causality="parameter" variability="tunable" initial="exact" description="The damper's coefficient in extension (dL/dt &lt; 0, rebound) over the one in compression, under either law: c_d or c_q times this factor on rebound. 1 (default): the same both ways; real dampers 1 to about 10 (a stiffer rebound against the bounce); up to 100">
      <Real unit="1" min="0" max="100" start="1"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="axialForceBC" valueReference="28" causality="output" variability="continuous" initial="calculated" description="Axial force of the two-force link BC, tension positive (negative: compression, as under a load), from the free bodies of the links under the spring-axis force T: -2 b T / (3 L); T = springForce + damperForce (the solid coil's top-out force with strutOnly below stroke = 0; the frozen spring on the bottoming stop, which acts between E and F beside the links; 0 off the ground)">
      <Real unit="N"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="axialForceAD" valueReference="29" causality="output" variability="continuous" initial="calculated" description="Axial force of the two-force link AD, tension positive: -2 b T / (3 L), equal to axialForceBC; T = springForce + damperForce (the solid coil's top-out force with strutOnly below stroke = 0; the frozen spring on the bottoming stop, which acts between E and F beside the links; 0 off the ground)">
      <Real unit="N"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="pinForceA" valueReference="30" causality="output" variability="continuous" initial="calculated" description="Resultant force at pin A (link BF and link AD): the magnitude of AD's axial force; T = springForce + damperForce (the solid coil's top-out force with strutOnly below stroke = 0; the frozen spring on the bottoming stop, which acts between E and F beside the links; 0 off the ground)">
      <Real unit="N"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="pinForceB" valueReference="31" causality="output" variability="continuous" initial="calculated" description="Resultant force at pin B: the magnitude of the force of link BC and the spring together on link BF (equal to pinForceD); T = springForce + damperForce (the solid coil's top-out force with strutOnly below stroke = 0; the frozen spring on the bottoming stop, which acts between E and F beside the links; 0 off the ground)">
      <Real unit="N"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="pinForceC" valueReference="32" causality="output" variability="continuous" initial="calculated" description="Resultant force at pin C (link DE and link BC): the magnitude of BC's axial force; T = springForce + damperForce (the solid coil's top-out force with strutOnly below stroke = 0; the frozen spring on the bottoming stop, which acts between E and F beside the links; 0 off the ground)">
      <Real unit="N"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="pinForceD" valueReference="33" causality="output" variability="continuous" initial="calculated" description="Resultant force at pin D: the magnitude of the force of link AD and the spring together on link DE; T a cos(alpha) / L for b = 1.5 a; T = springForce + damperForce (the solid coil's top-out force with strutOnly below stroke = 0; the frozen spring on the bottoming stop, which acts between E and F beside the links; 0 off the ground)">
      <Real unit="N"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="bendingMomentDE" valueReference="34" causality="output" variability="continuous" initial="calculated" description="Bending moment of the three-force link DE at its middle pin C: the moment of the load at E about C, positive under a compressing load: a b T sin(alpha) cos(alpha) / (3 L), which is (a/2) W cos(alpha) for b = 1.5 a with W = T h / (3 L) the load that balances T (under forceLaw 2 twice the paper's force); T = springForce + damperForce (the solid coil's top-out force with strutOnly below stroke = 0; the frozen spring on the bottoming stop, which acts between E and F beside the links; 0 off the ground)">
      <Real unit="N.m"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="bendingMomentBF" valueReference="35" causality="output" variability="continuous" initial="calculated" description="Bending moment of the three-force link BF at its middle pin A: the moment of the load at F about A, equal to bendingMomentDE; T = springForce + damperForce (the solid coil's top-out force with strutOnly below stroke = 0; the frozen spring on the bottoming stop, which acts between E and F beside the links; 0 off the ground)">
      <Real unit="N.m"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="11" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="12" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="13" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="14" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="15" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="16" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="17" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="18" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="19" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="20" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="21" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="22" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="23" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="31" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="32" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="33" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="34" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="35" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="36" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="37" dependencies="8 9" dependenciesKind="dependent dependent"/>
      <Unknown index="38" dependencies="8 9" dependenciesKind="dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
