<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="eye" instantiationToken="{cd8f3622-c00e-49cc-bcea-cbe2c2baeb6d}" description="Nonlinear horizontal eye plant (Martin &amp; Schovanec 1998, corrected): two Hill-type recti with tendons and activation dynamics, globe with inertia, damping and stiffness; 10 states, fixed-step RK4 or an error-controlled Rosenbrock method" version="0.1.0" license="MIT OR Apache-2.0" generationTool="oculomotor-fmu fmi3 0.1.0" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="eye" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="true" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="eye" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="deg/s">
      <BaseUnit s="-1" rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="deg/s2">
      <BaseUnit s="-2" rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="gf/s">
      <BaseUnit kg="1" m="1" s="-3" factor="0.00980665"/>
    </Unit>
    <Unit name="1/deg">
      <BaseUnit rad="-1" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s/deg">
      <BaseUnit s="1" rad="-1" factor="57.29577951308232"/>
    </Unit>
    <Unit name="gf">
      <BaseUnit kg="1" m="1" s="-2" factor="0.00980665"/>
    </Unit>
    <Unit name="gf/deg">
      <BaseUnit kg="1" m="1" s="-2" rad="-1" factor="0.5618796561619688"/>
    </Unit>
    <Unit name="gf.s/deg">
      <BaseUnit kg="1" m="1" s="-1" rad="-1" factor="0.5618796561619688"/>
    </Unit>
    <Unit name="gf.s2/deg">
      <BaseUnit kg="1" m="1" rad="-1" factor="0.5618796561619688"/>
    </Unit>
    <Unit name="gf2">
      <BaseUnit kg="2" m="2" s="-4" factor="9.61703842225e-5"/>
    </Unit>
    <Unit name="gf2/deg2">
      <BaseUnit kg="2" m="2" s="-4" rad="-2" factor="0.31570874800869225"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Angle" quantity="Angle" unit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="deg/s"/>
    <Float64Type name="Force" quantity="Force" unit="gf"/>
    <Float64Type name="Time" quantity="Time" unit="s"/>
    <Float64Type name="Inertia" quantity="MomentOfInertia" unit="gf.s2/deg"/>
    <Float64Type name="Damping" quantity="RotationalDampingConstant" unit="gf.s/deg"/>
    <Float64Type name="Stiffness" quantity="RotationalSpringConstant" unit="gf/deg"/>
    <Float64Type name="ForceSquared" quantity="ForceSquared" unit="gf2"/>
    <Float64Type name="ForceSquaredPerAngleSquared" quantity="ForceSquaredPerAngleSquared" unit="gf2/deg2"/>
    <Float64Type name="PerAngle" quantity="PerAngle" unit="1/deg"/>
    <Float64Type name="Dimensionless" quantity="Dimensionless" unit="1"/>
    <Float64Type name="InverseAngularVelocity" quantity="InverseAngularVelocity" unit="s/deg"/>
    <Float64Type name="NodeDisplacement" quantity="Angle" unit="deg"/>
    <Float64Type name="NodeVelocity" quantity="AngularVelocity" unit="deg/s"/>
    <Float64Type name="AngularAcceleration" quantity="AngularAcceleration" unit="deg/s2"/>
    <Float64Type name="NodeAcceleration" quantity="AngularAcceleration" unit="deg/s2"/>
    <Float64Type name="ForceRate" quantity="ForceRate" unit="gf/s"/>
    <EnumerationType name="Solver">
      <Item name="rk4" value="1" description="classical fixed-step RK4, a fixed cost per step"/>
      <Item name="rosenbrock" value="2" description="error-controlled L-stable Rosenbrock method with the analytic Jacobian (RODAS4; Rodas5P below tolerance 1e-7)"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life cycle: initialization, termination, reset, tunable parameter changes"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logStatusWarning" description="Warnings, e.g. a tendon force turning negative"/>
    <Category name="logStatusDiscard" description="Discarded steps: numerical blow-up or non-physiological state; the state before the step is kept"/>
    <Category name="logStatusError" description="Errors: bad arguments, illegal calls, rejected values, internal errors"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.5" stepSize="1.5625e-5"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="theta" valueReference="1" description="Eye angle (z1), positive towards muscle 1" causality="output" variability="continuous" initial="calculated" declaredType="Angle" unit="deg" nominal="10.0"/>
    <Float64 name="theta_dot" valueReference="2" description="Eye angular velocity (z2)" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="deg/s" nominal="400.0"/>
    <Float64 name="F_t1" valueReference="3" description="Tendon tension of muscle 1 (z7)" causality="output" variability="continuous" initial="calculated" declaredType="Force" unit="gf" nominal="20.0"/>
    <Float64 name="F_t2" valueReference="4" description="Tendon tension of muscle 2 (z8)" causality="output" variability="continuous" initial="calculated" declaredType="Force" unit="gf" nominal="20.0"/>
    <Float64 name="a1" valueReference="5" description="Activation of muscle 1 (z9), in force units" causality="output" variability="continuous" initial="calculated" declaredType="Force" unit="gf" nominal="100.0"/>
    <Float64 name="a2" valueReference="6" description="Activation of muscle 2 (z10), in force units" causality="output" variability="continuous" initial="calculated" declaredType="Force" unit="gf" nominal="100.0"/>
    <Float64 name="N1" valueReference="10" description="Neural drive of muscle 1 (agonist of a positive saccade); negative values act as 0" causality="input" variability="continuous" declaredType="Force" unit="gf" start="20.6"/>
    <Float64 name="N2" valueReference="11" description="Neural drive of muscle 2 (antagonist of a positive saccade); negative values act as 0" causality="input" variability="continuous" declaredType="Force" unit="gf" start="20.6"/>
    <Float64 name="s1" valueReference="20" description="Muscle-tendon node 1 displacement in the +theta direction (z3), deg-equivalent" causality="local" variability="continuous" initial="calculated" declaredType="NodeDisplacement" unit="deg" nominal="10.0"/>
    <Float64 name="s1_dot" valueReference="21" description="Node 1 velocity (z4)" causality="local" variability="continuous" initial="calculated" declaredType="NodeVelocity" unit="deg/s" nominal="400.0"/>
    <Float64 name="s2" valueReference="22" description="Muscle-tendon node 2 displacement in the +theta direction (z5), deg-equivalent" causality="local" variability="continuous" initial="calculated" declaredType="NodeDisplacement" unit="deg" nominal="10.0"/>
    <Float64 name="s2_dot" valueReference="23" description="Node 2 velocity (z6)" causality="local" variability="continuous" initial="calculated" declaredType="NodeVelocity" unit="deg/s" nominal="400.0"/>
    <Float64 name="T0" valueReference="30" description="Tendon tension at the primary position, N0*F_l(-s0) + F_pe(-s0)" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="Force" unit="gf"/>
    <Float64 name="der(theta)" valueReference="40" description="S1: d(theta)/dt" causality="local" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="deg/s" derivative="1"/>
    <Float64 name="der(theta_dot)" valueReference="41" description="S2: d(theta_dot)/dt" causality="local" variability="continuous" initial="calculated" declaredType="AngularAcceleration" unit="deg/s2" derivative="2"/>
    <Float64 name="der(s1)" valueReference="42" description="S3: d(s1)/dt" causality="local" variability="continuous" initial="calculated" declaredType="NodeVelocity" unit="deg/s" derivative="20"/>
    <Float64 name="der(s1_dot)" valueReference="43" description="S4: d(s1_dot)/dt" causality="local" variability="continuous" initial="calculated" declaredType="NodeAcceleration" unit="deg/s2" derivative="21"/>
    <Float64 name="der(s2)" valueReference="44" description="S5: d(s2)/dt" causality="local" variability="continuous" initial="calculated" declaredType="NodeVelocity" unit="deg/s" derivative="22"/>
    <Float64 name="der(s2_dot)" valueReference="45" description="S6: d(s2_dot)/dt" causality="local" variability="continuous" initial="calculated" declaredType="NodeAcceleration" unit="deg/s2" derivative="23"/>
    <Float64 name="der(F_t1)" valueReference="46" description="S7: d(F_t1)/dt" causality="local" variability="continuous" initial="calculated" declaredType="ForceRate" unit="gf/s" derivative="3"/>
    <Float64 name="der(F_t2)" valueReference="47" description="S8: d(F_t2)/dt" causality="local" variability="continuous" initial="calculated" declaredType="ForceRate" unit="gf/s" derivative="4"/>
    <Float64 name="der(a1)" valueReference="48" description="S9: d(a1)/dt" causality="local" variability="continuous" initial="calculated" declaredType="ForceRate" unit="gf/s" derivative="5"/>
    <Float64 name="der(a2)" valueReference="49" description="S10: d(a2)/dt" causality="local" variability="continuous" initial="calculated" declaredType="ForceRate" unit="gf/s" derivative="6"/>
    <Float64 name="J" valueReference="100" description="Globe inertia J_g" causality="parameter" variability="fixed" initial="exact" declaredType="Inertia" unit="gf.s2/deg" start="4.3e-5" min="5e-324"/>
    <Float64 name="B" valueReference="101" description="Globe viscosity B_g" causality="parameter" variability="fixed" initial="exact" declaredType="Damping" unit="gf.s/deg" start="0.06" min="0.0"/>
    <Float64 name="K" valueReference="102" description="Globe stiffness K_g" causality="parameter" variability="fixed" initial="exact" declaredType="Stiffness" unit="gf/deg" start="0.5" min="0.0"/>
    <Float64 name="Kt" valueReference="103" description="Tendon (series elastic) stiffness K_t" causality="parameter" variability="fixed" initial="exact" declaredType="Stiffness" unit="gf/deg" start="2.5" min="5e-324"/>
    <Float64 name="M" valueReference="104" description="Muscle mass lumped at the node M_m" causality="parameter" variability="fixed" initial="exact" declaredType="Inertia" unit="gf.s2/deg" start="1e-5" min="5e-324"/>
    <Float64 name="Bm" valueReference="105" description="Passive muscle viscosity B_m" causality="parameter" variability="fixed" initial="exact" declaredType="Damping" unit="gf.s/deg" start="0.02" min="0.0"/>
    <Float64 name="pe_a" valueReference="106" description="F_pe(l) = pe_a*l + sqrt(pe_b*l^2 + pe_c): linear coefficient" causality="parameter" variability="fixed" initial="exact" declaredType="Stiffness" unit="gf/deg" start="1.23"/>
    <Float64 name="pe_b" valueReference="107" description="F_pe: quadratic coefficient under the root" causality="parameter" variability="fixed" initial="exact" declaredType="ForceSquaredPerAngleSquared" unit="gf2/deg2" start="0.0009" min="0.0"/>
    <Float64 name="pe_c" valueReference="108" description="F_pe: constant under the root (passive tension at reference length squared)" causality="parameter" variability="fixed" initial="exact" declaredType="ForceSquared" unit="gf2" start="1.0" min="5e-324"/>
    <Float64 name="fl_k" valueReference="109" description="Active force-length slope: F_l(l) = 1 + fl_k*l" causality="parameter" variability="fixed" initial="exact" declaredType="PerAngle" unit="1/deg" start="0.0"/>
    <Float64 name="hill_A" valueReference="110" description="Hill constant A_H: F_v(v) = max(0, 1 - A_H*v/(b_H + v)) for shortening v &gt;= 0" causality="parameter" variability="fixed" initial="exact" declaredType="Dimensionless" unit="1" start="1.25" min="0.0"/>
    <Float64 name="hill_b" valueReference="111" description="Hill constant b_H" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" unit="deg/s" start="1000.0" min="5e-324"/>
    <Float64 name="ecc_k" valueReference="112" description="Eccentric slope: F_v(v) = 1 + ecc_k*|v| for lengthening v &lt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="InverseAngularVelocity" unit="s/deg" start="0.003" min="0.0"/>
    <Float64 name="N0" valueReference="113" description="Drive and activation of both muscles at the primary position" causality="parameter" variability="fixed" initial="exact" declaredType="Force" unit="gf" start="20.6" min="0.0"/>
    <Float64 name="s0" valueReference="114" description="Shortening of both muscles at the primary position, deg-equivalent" causality="parameter" variability="fixed" initial="exact" declaredType="NodeDisplacement" unit="deg" start="5.6"/>
    <Float64 name="tau1_act" valueReference="115" description="Muscle 1 activation time constant (drive above activation); seed: (11.7 - 0.2*A) ms for an A-degree saccade" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" start="0.0097" min="5e-324"/>
    <Float64 name="tau1_deact" valueReference="116" description="Muscle 1 deactivation time constant (drive at or below activation)" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" start="0.002" min="5e-324"/>
    <Float64 name="tau2_act" valueReference="117" description="Muscle 2 activation time constant" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" start="0.0019" min="5e-324"/>
    <Float64 name="tau2_deact" valueReference="118" description="Muscle 2 deactivation time constant" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" start="0.0024" min="5e-324"/>
    <Float64 name="theta_max" valueReference="119" description="A step ending with |theta| above this is discarded (state kept)" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" unit="deg" start="90.0" min="5e-324"/>
    <Float64 name="rk4_substep" valueReference="120" description="Largest RK4 substep; each communication step uses ceil(h/rk4_substep) equal substeps" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" start="1e-5" min="1e-8" max="0.01"/>
    <Enumeration name="solver" valueReference="121" description="Integrator: rk4 (fixed-step, fixed cost per step) or rosenbrock (error-controlled, stiff)" causality="parameter" variability="fixed" initial="exact" declaredType="Solver" start="1"/>
    <Float64 name="tolerance" valueReference="122" description="Relative tolerance of rosenbrock, per state against max(nominal, |z|); the stricter of this and the experiment&apos;s tolerance (fmi2SetupExperiment, fmi3EnterInitializationMode) applies" causality="parameter" variability="fixed" initial="exact" declaredType="Dimensionless" unit="1" start="1e-6" min="1e-12" max="0.01"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
    <Output valueReference="2"/>
    <Output valueReference="3"/>
    <Output valueReference="4"/>
    <Output valueReference="5"/>
    <Output valueReference="6"/>
    <ContinuousStateDerivative valueReference="40"/>
    <ContinuousStateDerivative valueReference="41"/>
    <ContinuousStateDerivative valueReference="42"/>
    <ContinuousStateDerivative valueReference="43"/>
    <ContinuousStateDerivative valueReference="44"/>
    <ContinuousStateDerivative valueReference="45"/>
    <ContinuousStateDerivative valueReference="46"/>
    <ContinuousStateDerivative valueReference="47"/>
    <ContinuousStateDerivative valueReference="48"/>
    <ContinuousStateDerivative valueReference="49"/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="49"/>
  </ModelStructure>
</fmiModelDescription>
