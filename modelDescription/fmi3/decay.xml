<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="decay" instantiationToken="{0d1e2c3a-7b6f-4e59-8a41-d3ca90000001}" description="Toy FMU for the tests of the FMI layers: dx/dt = -k*x + u" version="0.1.0" license="MIT OR Apache-2.0" generationTool="oculomotor-fmu fmi3 0.1.0" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="decay" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" needsCompletedIntegratorStep="true" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="decay" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64Type name="Value" quantity="Dimensionless" unit="1"/>
    <Float64Type name="Rate" quantity="Rate" unit="1/s"/>
    <EnumerationType name="Method">
      <Item name="euler" value="1" description="explicit Euler"/>
      <Item name="midpoint" value="2" description="explicit midpoint (second order)"/>
    </EnumerationType>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="x" valueReference="1" description="The state" causality="output" variability="continuous" initial="calculated" declaredType="Value" unit="1" nominal="1.0" min="-100.0" max="100.0"/>
    <Float64 name="der(x)" valueReference="2" description="-k*x + u" causality="local" variability="continuous" initial="calculated" declaredType="Rate" unit="1/s" derivative="1"/>
    <Float64 name="k" valueReference="3" description="Rate constant" causality="parameter" variability="fixed" initial="exact" declaredType="Rate" unit="1/s" start="2.0" min="0.1" max="1000.0"/>
    <Float64 name="u" valueReference="4" description="Input" causality="input" variability="continuous" declaredType="Value" unit="1" start="0.0" min="-10.0" max="10.0"/>
    <Boolean name="frozen" valueReference="5" description="Hold x" causality="input" variability="discrete" start="false"/>
    <Int32 name="substeps" valueReference="6" description="Steps per communication step" causality="parameter" variability="tunable" initial="exact" start="1" min="1" max="1000"/>
    <Enumeration name="method" valueReference="7" description="Integration method" causality="parameter" variability="fixed" initial="exact" declaredType="Method" start="1"/>
    <Int32 name="steps" valueReference="8" description="Communication steps completed" causality="output" variability="discrete" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
    <Output valueReference="8"/>
    <ContinuousStateDerivative valueReference="2"/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="8"/>
  </ModelStructure>
</fmiModelDescription>
