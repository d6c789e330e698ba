<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Trivial"
  guid="{5c2b1e7a-3f4d-4b8e-9a61-0d7c2e8f4a13}"
  description="Van der Pol oscillator, forward Euler at 1e-3 per internal step: the yardstick FMU of scripts/bench_fmpy.py"
  generationTool="hand-written" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Trivial" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="1e-3"/>
  <ModelVariables>
    <ScalarVariable name="x0" valueReference="0" causality="output" variability="continuous" initial="exact">
      <Real start="2"/>
    </ScalarVariable>
    <ScalarVariable name="x1" valueReference="1" causality="output" variability="continuous" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu" valueReference="2" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="2"/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
