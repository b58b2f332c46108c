<?xml version="1.0" encoding="UTF-8"?>
<!--
  Source of the FMU's modelDescription.xml. crates/gear-load generates its variable
  table (value references, types, start values, capability flags) from this
  file, and the packaging step replaces the guid placeholder with a hash of
  the variable table, so the code and the XML cannot disagree.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="FourBarLandingGear"
  guid="{@GUID@}"
  description="Static load-deflection behaviour of a UAV landing gear built on a four-bar linkage with a coil spring (Son, Adipta and Bur, Int. J. Technology 10(8), 2019)"
  author="fourbar-landing-gear developers"
  version="@VERSION@"
  generationTool="fourbar-landing-gear packaging (build.rs)"
  variableNamingConvention="flat"
  numberOfEventIndicators="2">

  <!-- No continuous states: the outputs are algebraic in the inputs. The two
       event indicators are capacity - W and W - W(full extension). -->
  <ModelExchange
    modelIdentifier="FourBarLandingGear"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="FourBarLandingGear"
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
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="1"/>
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
  </TypeDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Where an overload episode starts and where it ends (one message each)"/>
    <Category name="logStatusWarning" description="Warnings: with warnOnOverload = true, every call that computes an overloaded configuration"/>
    <Category name="logStatusError" description="Errors: invalid parameters or inputs, illegal call sequences, bad arguments"/>
    <Category name="logStatusFatal" description="Fatal errors: an internal failure (a caught panic); the instance is unusable"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logAll" description="Everything above"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>

  <VendorAnnotations>
    <Tool name="fourbar-landing-gear">
      <!-- FMI 3.0 only (the FMI 2.0 render drops this Tool): the event indicators
           as FMI 3.0 variables, in the order of fmi3GetEventIndicators; value
           references, also in dependencies, are apart from the variables'. -->
      <EventIndicator name="capacityMargin" valueReference="101" unit="N" dependencies="7 8" dependenciesKind="dependent dependent" description="Event indicator capacity - W: positive while the load is below the capacity, zero at the snap-through"/>
      <EventIndicator name="extensionMargin" valueReference="102" unit="N" dependencies="7 8" dependenciesKind="dependent dependent" description="Event indicator W - W(full extension): positive while the pull is short of full extension"/>
    </Tool>
  </VendorAnnotations>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="a" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Length of links DE and BF (must be positive: min is the least positive normal number, FMI having no exclusive bound)">
      <Real unit="m" min="2.2250738585072014e-308" start="0.2"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="b" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Length of links BC and AD (must exceed a/2, so positive: min is the least positive normal number, FMI having no exclusive bound)">
      <Real unit="m" min="2.2250738585072014e-308" start="0.3"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="L0" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Free length of the coil spring DB (between b - a/2 and b + a/2)">
      <Real unit="m" min="2.2250738585072014e-308" start="0.24"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="k_s" valueReference="4" causality="parameter" variability="tunable" initial="exact" description="Spring constant of the coil spring (must be positive: min is the least positive normal number, FMI having no exclusive bound)">
      <Real unit="N/m" min="2.2250738585072014e-308" start="100000"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="g" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration acting on the supported mass (must not be negative)">
      <Real unit="m/s2" min="0" start="9.81"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="forceLaw" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Load law: 1 exact (virtual work, default), 2 the paper's eq. 8 (half the exact load for b = 1.5 a)">
      <Enumeration declaredType="ForceLaw" start="1"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="mass" valueReference="7" causality="input" variability="continuous" description="Supported mass (must not be negative)">
      <Real unit="kg" min="0" start="40"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="load" valueReference="8" causality="input" variability="continuous" description="Extra vertical load, positive downwards (compressing); total W = mass*g + load">
      <Real unit="N" start="0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="verticalLoad" valueReference="9" causality="output" variability="continuous" initial="calculated" description="Total vertical load W = mass*g + load applied between the pins E and F">
      <Real unit="N"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="deflection" valueReference="10" causality="output" variability="continuous" initial="calculated" description="Deflection from the unloaded state: height(unloaded) - height">
      <Real unit="m"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="height" valueReference="11" causality="output" variability="continuous" initial="calculated" description="Mechanism height h: the pin distance |EF| (forceLaw 1) or X_m of eq. 6 (forceLaw 2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="alpha" valueReference="12" causality="output" variability="continuous" initial="calculated" description="Angle of links DE and BF to the horizontal">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="beta" valueReference="13" causality="output" variability="continuous" initial="calculated" description="Angle of links BC and AD: 180 deg - alpha">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="theta3" valueReference="14" causality="output" variability="continuous" initial="calculated" description="Inclination of the spring DB: alpha - theta4 (eq. 5)">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="theta4" valueReference="15" causality="output" variability="continuous" initial="calculated" description="Angle DBC between the spring and link BC (eq. 4)">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="springLength" valueReference="16" causality="output" variability="continuous" initial="calculated" description="Spring length L = |DB| (eq. 2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="springForce" valueReference="17" causality="output" variability="continuous" initial="calculated" description="Spring tension k_s (L - L0)">
      <Real unit="N"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="stiffness" valueReference="18" causality="output" variability="continuous" initial="calculated" description="Tangent stiffness dW/dx of the gear at the current load">
      <Real unit="N/m"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="capacity" valueReference="19" causality="calculatedParameter" variability="tunable" initial="calculated" description="Load capacity: the snap-through peak load, past which there is no static equilibrium">
      <Real unit="N"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="overloaded" valueReference="20" causality="output" variability="discrete" initial="calculated" description="True when W is outside the stable range (above capacity, or a pull beyond full extension); outputs then hold the limiting configuration">
      <Boolean/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="warnOnOverload" valueReference="21" causality="parameter" variability="tunable" initial="exact" description="If true, a call that computes an overloaded configuration returns fmi2Warning; if false (default) it returns fmi2OK and overloaded is the signal, with one logEvents message where an overload starts and one where it ends">
      <Boolean start="false"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="loadRatio" valueReference="22" causality="output" variability="continuous" initial="calculated" description="Utilisation W / capacity: 1 at the snap-through peak, negative for a pull">
      <Real unit="1"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="axialForceBC" valueReference="23" causality="output" variability="continuous" initial="calculated" description="Axial force of the two-force link BC, tension positive (negative: compression, as under a load), from the free bodies of the links under the spring-axis force T: -2 b T / (3 L); T = springForce (in an overload, that of the held configuration)">
      <Real unit="N"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="axialForceAD" valueReference="24" causality="output" variability="continuous" initial="calculated" description="Axial force of the two-force link AD, tension positive: -2 b T / (3 L), equal to axialForceBC; T = springForce (in an overload, that of the held configuration)">
      <Real unit="N"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="pinForceA" valueReference="25" causality="output" variability="continuous" initial="calculated" description="Resultant force at pin A (link BF and link AD): the magnitude of AD's axial force; T = springForce (in an overload, that of the held configuration)">
      <Real unit="N"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="pinForceB" valueReference="26" causality="output" variability="continuous" initial="calculated" description="Resultant force at pin B: the magnitude of the force of link BC and the spring together on link BF (equal to pinForceD); T = springForce (in an overload, that of the held configuration)">
      <Real unit="N"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="pinForceC" valueReference="27" causality="output" variability="continuous" initial="calculated" description="Resultant force at pin C (link DE and link BC): the magnitude of BC's axial force; T = springForce (in an overload, that of the held configuration)">
      <Real unit="N"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="pinForceD" valueReference="28" causality="output" variability="continuous" initial="calculated" description="Resultant force at pin D: the magnitude of the force of link AD and the spring together on link DE; T a cos(alpha) / L for b = 1.5 a; T = springForce (in an overload, that of the held configuration)">
      <Real unit="N"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="bendingMomentDE" valueReference="29" causality="output" variability="continuous" initial="calculated" description="Bending moment of the three-force link DE at its middle pin C: the moment of the load at E about C, positive under a compressing load: a b T sin(alpha) cos(alpha) / (3 L), which is (a/2) W cos(alpha) for b = 1.5 a with W = T h / (3 L) the load that balances T (under forceLaw 2 twice the paper's force); T = springForce (in an overload, that of the held configuration)">
      <Real unit="N.m"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="bendingMomentBF" valueReference="30" causality="output" variability="continuous" initial="calculated" description="Bending moment of the three-force link BF at its middle pin A: the moment of the load at F about A, equal to bendingMomentDE; T = springForce (in an overload, that of the held configuration)">
      <Real unit="N.m"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="10" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="11" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="12" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="13" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="14" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="15" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="16" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="17" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="18" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="20" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="22" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="23" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="24" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="25" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="26" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="27" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="28" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="29" dependencies="7 8" dependenciesKind="dependent dependent"/>
      <Unknown index="30" dependencies="7 8" dependenciesKind="dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="9"/>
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
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
