<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="fmi3_arrays" instantiationToken="{a3f1c2e4-29de-4c1b-9a37-fmi3arrays}"
                     description="x[k+1] = x[k] + h (A x[k] + u), y = x (tests/host/fmi3_arrays.c)">
  <CoSimulation modelIdentifier="fmi3_arrays" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="A" valueReference="1" causality="parameter" variability="fixed" start="-1 0.5 -0.25 -2">
      <Dimension start="2"/>
      <Dimension start="2"/>
    </Float64>
    <Float64 name="u" valueReference="2" causality="input" start="0.5 -0.3">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="x0" valueReference="3" causality="parameter" variability="fixed" start="1 -1">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="y" valueReference="4" causality="output">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="s" valueReference="5" causality="output" variability="discrete"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies="3"/>
    <InitialUnknown valueReference="5" dependencies="1"/>
  </ModelStructure>
</fmiModelDescription>
