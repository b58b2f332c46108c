<?xml version="1.0" encoding="UTF-8"?>
<!-- The layer's test model: one continuous state x' = u - x, an output
     y = k u + x with a condition `high` (y > 1) and its event indicator 1 - y. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Mock"
  guid="{@GUID@}"
  description="The FMI layer's test model"
  generationTool="fmi2 tests"
  variableNamingConvention="flat"
  numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="Mock" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="Mock" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <LogCategories>
    <Category name="logEvents" description="Conditions beginning and ending"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusError" description="Errors"/>
    <Category name="logStatusFatal" description="Fatal errors"/>
    <Category name="logCalls" description="Calls"/>
    <Category name="logAll" description="Everything"/>
  </LogCategories>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="k" valueReference="1" causality="parameter" variability="tunable" initial="exact" description="Gain">
      <Real start="2"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="u" valueReference="2" causality="input" variability="continuous" description="Input; 13 makes the model panic">
      <Real start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="x" valueReference="3" causality="local" variability="continuous" initial="exact" description="The state">
      <Real start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="der(x)" valueReference="4" causality="local" variability="continuous" initial="calculated" description="u - x">
      <Real derivative="3"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="y" valueReference="5" causality="output" variability="continuous" initial="calculated" description="k u + x">
      <Real/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="high" valueReference="6" causality="output" variability="discrete" initial="calculated" description="y > 1">
      <Boolean/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="mode" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="1 or 2">
      <Integer start="1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="loud" valueReference="8" causality="parameter" variability="tunable" initial="exact" description="Warn while high">
      <Boolean start="false"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="2 3" dependenciesKind="dependent dependent"/>
      <Unknown index="6" dependencies="2 3" dependenciesKind="dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="4" dependencies="2 3" dependenciesKind="dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
