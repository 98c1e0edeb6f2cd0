<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="saccade_generator" guid="{3c9e4b71-52d8-4f0a-b6e2-9a1d7c5f0e41}" description="Pulse-step saccade generator (Martin &amp; Schovanec 1998, section 4.2 of docs/model.md): neural drives N1, N2 of the eye plant&apos;s two recti for one saccade, with an optional pulse-height cap and antagonist floor" version="0.1.0" license="MIT OR Apache-2.0" generationTool="oculomotor-fmu fmi2 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="saccade_generator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="gf">
      <BaseUnit kg="1" m="1" s="-2" factor="0.00980665"/>
    </Unit>
    <Unit name="s/deg">
      <BaseUnit s="1" rad="-1" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s/deg2">
      <BaseUnit s="1" rad="-2" factor="3282.806350011744"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="deg"/>
    </SimpleType>
    <SimpleType name="Force">
      <Real quantity="Force" unit="gf"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="TimePerAngle">
      <Real quantity="TimePerAngle" unit="s/deg"/>
    </SimpleType>
    <SimpleType name="TimePerAngleSquared">
      <Real quantity="TimePerAngleSquared" unit="s/deg2"/>
    </SimpleType>
    <SimpleType name="Law">
      <Enumeration>
        <Item name="seed" value="1" description="the seed&apos;s law (docs/model.md 4.2): the paper&apos;s figures; too fast above 15 deg"/>
        <Item name="human" value="2" description="fitted to the human main sequence (docs/human-saccades.md); coefficients human_*"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life cycle: initialization, termination, reset, tunable parameter changes"/>
    <Category name="logCalls" description="Every fmi2 function call with its arguments"/>
    <Category name="logStatusWarning" description="Warnings, e.g. a tendon force turning negative"/>
    <Category name="logStatusDiscard" description="Discarded steps: numerical blow-up or non-physiological state; the state before the step is kept"/>
    <Category name="logStatusError" description="Errors: bad arguments, illegal calls, rejected values, internal errors"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.5" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="N1" valueReference="1" description="Neural drive of muscle 1 (agonist of a positive saccade); connect to the plant&apos;s N1" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="gf"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="N2" valueReference="2" description="Neural drive of muscle 2 (agonist of a negative saccade); connect to the plant&apos;s N2" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="gf"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="amplitude" valueReference="100" description="Saccade amplitude A: positive towards muscle 1; negative towards muscle 2 (the muscles&apos; roles swap)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="deg" start="10.0" min="-50.0" max="50.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="onset" valueReference="101" description="Start of the agonist pulse and of the antagonist pause (simulation time)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" start="0.05" min="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="pulse_width" valueReference="102" description="Agonist pulse width T1; 0 = the law&apos;s width (seed: (10 + |A|) ms). The antagonist pause lasts T1 + 6 ms (human law: T1 + 6 ms S)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="pulse_max" valueReference="103" description="Cap on the agonist pulse height; 0 = no cap (the law&apos;s height, seed: 55 + 11|A|). The width stays the law&apos;s, so above the cap the width alone codes the amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Force" unit="gf" start="0.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="antagonist_floor" valueReference="104" description="true = floor the antagonist step at 0 and add the deficit to the agonist step (keeps N1s - N2s = 3.09|A|); false = the seed&apos;s 20.6 - 0.74|A|, negative above 27.8 deg. Seed law only (the human law&apos;s antagonist step is never negative)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="N0" valueReference="105" description="Drive of both muscles at rest (the plant&apos;s N0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Force" unit="gf" start="20.6" min="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="law" valueReference="106" description="Which law codes the amplitude: seed (the paper&apos;s, default) or human (fitted to the human main sequence)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Law" start="1"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="human_burst_max" valueReference="110" description="Human law: pulse height above N0 once the burst has saturated; pulse = N0 + human_burst_max S, S = 1 - exp(-|A| / human_burst_saturation)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Force" unit="gf" start="371.38" min="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="human_burst_saturation" valueReference="111" description="Human law: amplitude scale of the burst&apos;s saturation S (also of the antagonist pause&apos;s extension 6 ms S)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="deg" start="48.193" min="5e-324"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="human_width_build" valueReference="112" description="Human law: part of the pulse width that builds up over the first degrees; T1 = human_width_build (1 - exp(-|A| / human_width_build_saturation)) + human_width_slope |A| + human_width_curvature A^2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" start="0.020073" min="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="human_width_build_saturation" valueReference="113" description="Human law: amplitude scale over which human_width_build builds up" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="deg" start="3.0685" min="5e-324"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="human_width_slope" valueReference="114" description="Human law: linear growth of the pulse width with the amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TimePerAngle" unit="s/deg" start="0.0015533" min="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="human_width_curvature" valueReference="115" description="Human law: quadratic growth of the pulse width with the amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TimePerAngleSquared" unit="s/deg2" start="8.3157e-6" min="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="tau1_act" valueReference="200" description="Plant time constant for this saccade: bind to the plant&apos;s tau1_act (agonist: seed law (11.7 - 0.2|A|) ms, human law 12 ms, if muscle 1 is the agonist; else 1.9 ms)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="tau1_deact" valueReference="201" description="Plant time constant for this saccade: bind to the plant&apos;s tau1_deact (2.0 ms agonist, 2.4 ms antagonist)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="tau2_act" valueReference="202" description="Plant time constant for this saccade: bind to the plant&apos;s tau2_act (agonist: seed law (11.7 - 0.2|A|) ms, human law 12 ms, if muscle 2 is the agonist; else 1.9 ms)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="tau2_deact" valueReference="203" description="Plant time constant for this saccade: bind to the plant&apos;s tau2_deact (2.0 ms agonist, 2.4 ms antagonist)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="pulse_height" valueReference="210" description="Agonist pulse height in force (after the cap)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Force" unit="gf"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="pulse_duration" valueReference="211" description="Agonist pulse width T1" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="pause_duration" valueReference="212" description="Antagonist pause T2 = T1 + 6 ms (human law: T1 + 6 ms S)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="agonist_step" valueReference="213" description="Agonist drive after the pulse" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Force" unit="gf"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="antagonist_step" valueReference="214" description="Antagonist drive after the pause (the plant uses max(N, 0))" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Force" unit="gf"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
