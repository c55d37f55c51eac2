"""The rotor as FMI 2.0 co-simulation FMUs, one module per concern:

* :mod:`.variables`: the ONE variable table both FMUs are built from (names, units, limits, value
  references), with its C header ``sources/fmu_variables.h``;
* :mod:`.slave`: the pythonfmu slave ``AutorotatingRotor`` (the engine in Python hosts);
* :mod:`.entry`: what runs inside the pythonfmu FMU (which copy of rotor_fmu, the FMU state);
* :mod:`.build`: ``rotor-fmu build-fmu`` (both FMUs; units and types in modelDescription.xml);
* :mod:`.native`: the native ``AutorotatingRotorNative`` FMU's builder, from ``sources/`` (the
  model's equations in rotor_model.c, the FMI plumbing in fmi2_cs.c, the C81 reader) and the C
  kernel;
* :mod:`.batch`: fmpy batch runs over a grid.

``rotor_fmu.fmu.AutorotatingRotor`` is the slave class (imported on first use: pythonfmu loads only
then).
"""


def __getattr__(name):
    if name == "AutorotatingRotor":
        from .slave import AutorotatingRotor

        return AutorotatingRotor
    raise AttributeError(f"module 'rotor_fmu.fmu' has no attribute {name!r}")
