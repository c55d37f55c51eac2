"""rotor-fmu: the transient simulation method (TSM) for a rotor in forward autorotation.

The seed paper ("The adverse cyclic and collective pitch effect in a rotor") is the
specification; equation and section numbers in the code refer to it.

The public API (imported lazily, so that ``import rotor_fmu`` stays cheap)::

    from rotor_fmu import CaseInputs, Simulation, load_config, run_case

    result = run_case(CaseInputs(theta0_deg=2.0, b1_deg=0.0, alpha_s_deg=10.0, v_fts=200.0))
    result.status, result.omega_rpm, result.lift_lbf

=====================  ==========================================================
name                   what it is
=====================  ==========================================================
``RotorConfig``        the rotor, air, criteria, inflow and numerics (frozen dataclasses)
``load_config``        a rotor TOML file -> RotorConfig (the seed's Table 1 without a path)
``config_to_dict``,    RotorConfig <-> the rotor file's structure as a dict
``config_from_dict``
``CaseInputs``         one case: theta0, B1, alpha_s, V (deg, ft/s), A1 and the air optional
``CaseResult``         what a case ends with (the ``rotor-fmu case --json`` keys)
``Simulation``         many cases marched together; co-simulation access
``run_case``,          one case / many cases to their verdicts
``run_batch``
``run_sweep``          a resumable paper-scale sweep over a grid into a results CSV
``build_fmu``          the AutorotatingRotor FMU (FMI 2.0 co-simulation)
``Verdict``            steady, flap_divergence, rotor_stall, overspeed, timeout
``InputError``         what bad input raises: its message names the input and what is allowed
=====================  ==========================================================
"""

__version__ = "0.1.0"

_EXPORTS = {
    "RotorConfig": "rotor",
    "load_config": "rotor",
    "config_to_dict": "rotor",
    "config_from_dict": "rotor",
    "CaseInputs": "simulation",
    "CaseResult": "simulation",
    "Simulation": "simulation",
    "run_case": "simulation",
    "run_batch": "simulation",
    "run_sweep": "sweep",
    "build_fmu": "fmu.build",
    "Verdict": "verdicts",
    "InputError": "errors",
}

__all__ = ["__version__", *_EXPORTS]


def __getattr__(name):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'rotor_fmu' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f"rotor_fmu.{module}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
