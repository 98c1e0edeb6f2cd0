<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="decay" guid="{0d1e2c3a-7b6f-4e59-8a41-d3ca90000001}" description="Toy FMU for the tests of the FMI layers: dx/dt = -k*x + u" version="0.1.0" license="MIT OR Apache-2.0" generationTool="oculomotor-fmu fmi2 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="decay" needsExecutionTool="false" completedIntegratorStepNotNeeded="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="decay" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Value">
      <Real quantity="Dimensionless" unit="1"/>
    </SimpleType>
    <SimpleType name="Rate">
      <Real quantity="Rate" unit="1/s"/>
    </SimpleType>
    <SimpleType name="Method">
      <Enumeration>
        <Item name="euler" value="1" description="explicit Euler"/>
        <Item name="midpoint" value="2" description="explicit midpoint (second order)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life cycle: initialization, termination, reset, tunable parameter changes"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logStatusWarning" description="Warnings, e.g. a tendon force turning negative"/>
    <Category name="logStatusDiscard" description="Discarded steps: numerical blow-up or non-physiological state; the state before the step is kept"/>
    <Category name="logStatusError" description="Errors: bad arguments, illegal calls, rejected values, internal errors"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="x" valueReference="1" description="The state" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Value" unit="1" nominal="1.0" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="der(x)" valueReference="2" description="-k*x + u" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="Rate" unit="1/s" derivative="1"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="k" valueReference="3" description="Rate constant" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Rate" unit="1/s" start="2.0" min="0.1" max="1000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="u" valueReference="4" description="Input" causality="input" variability="continuous">
      <Real declaredType="Value" unit="1" start="0.0" min="-10.0" max="10.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="frozen" valueReference="5" description="Hold x" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="substeps" valueReference="6" description="Steps per communication step" causality="parameter" variability="tunable" initial="exact">
      <Integer start="1" min="1" max="1000"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="method" valueReference="7" description="Integration method" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Method" start="1"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="steps" valueReference="8" description="Communication steps completed" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="8"/>
    </Outputs>
    <Derivatives>
      <Unknown index="2"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
