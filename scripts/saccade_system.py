"""The coupled saccade, generator FMU driving the eye FMU, through the packaged FMUs.

One module for the demo (scripts/saccade_demo.py), the figures (scripts/figures.py) and the
tests (tests/python/test_ssp.py, ...). Three ways to run the coupled system:

``simulate_ssp_saccade``  target/fmu/saccade.ssp with fmpy's SSP runner
                          (fmpy.ssp.simulation.simulate_ssp), with the two corrections that
                          runner needs (see its docstring).
``build_container``       fmu-manipulation-toolbox's fmucontainer: the SSP as one FMU.
``CoupledSaccade``        a small fixed-step master in this process over one generator and one
                          eye instance, reused for any number of saccades (the figures' sweep).

The plant's activation time constants depend on the amplitude (docs/model.md section 5). The
generator calculates them (calculated parameters ``tau1_act``, ``tau1_deact``, ``tau2_act``,
``tau2_deact``); whoever runs the system copies them onto the plant's parameters of the same
names: ``coupled_parameters`` does that for the SSP's system parameters, ``CoupledSaccade``
does it itself.
"""

from __future__ import annotations

import atexit
import shutil
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
FMU_DIR = ROOT / "target" / "fmu"
EYE_FMU = FMU_DIR / "eye.fmu"
GENERATOR_FMU = FMU_DIR / "saccade_generator.fmu"
SSP_FILE = FMU_DIR / "saccade.ssp"

#: The plant's time constants that follow the amplitude (generator: calculated parameters).
PLANT_TIME_CONSTANTS = ("tau1_act", "tau1_deact", "tau2_act", "tau2_deact")
#: The generator's parameters (also system parameters of saccade.ssp).
GENERATOR_PARAMETERS = ("amplitude", "onset", "pulse_width", "pulse_max", "antagonist_floor", "N0")
#: The eye's outputs (also system outputs of saccade.ssp).
OUTPUTS = ("theta", "theta_dot", "F_t1", "F_t2", "a1", "a2")

BUILD_HINT = "run `cargo run --release -p fmu-build` from the repository root first"


def _require(path: Path) -> Path:
    if not Path(path).is_file():
        raise FileNotFoundError(f"{path} not found: {BUILD_HINT}")
    return Path(path)


class Slave:
    """One co-simulation instance of an FMU through fmpy's FMU2Slave, reusable: ``start`` resets
    it (fmi2Reset) when it has run before, so many simulations share one instance."""

    def __init__(self, fmu_path: Path, instance_name: str):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.path = _require(fmu_path)
        self.model_description = read_model_description(str(self.path))
        self.unzipdir = extract(str(self.path))
        self.vr = {v.name: v.valueReference for v in self.model_description.modelVariables}
        self.fmu = FMU2Slave(guid=self.model_description.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=self.model_description.coSimulation.modelIdentifier,
                             instanceName=instance_name)
        self.fmu.instantiate()
        self._used = False

    def refs(self, names: Iterable[str]) -> list[int]:
        return [self.vr[n] for n in names]

    def start(self, start_values: Mapping[str, float] | None = None, start_time: float = 0.0):
        """Reset if needed, set start values, initialize; the instance is then at start_time."""
        if self._used:
            self.fmu.reset()
        self._used = True
        self.fmu.setupExperiment(startTime=start_time)
        if start_values:
            self.set(start_values)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def set(self, values: Mapping[str, float]):
        types = {v.name: v.type for v in self.model_description.modelVariables}
        flags = {k: v for k, v in values.items() if types[k] == "Boolean"}
        reals = {k: v for k, v in values.items() if k not in flags}
        if reals:
            self.fmu.setReal(self.refs(reals), [float(v) for v in reals.values()])
        if flags:
            self.fmu.setBoolean(self.refs(flags), [bool(v) for v in flags.values()])

    def get(self, names: Iterable[str]) -> list[float]:
        names = list(names)
        return list(self.fmu.getReal(self.refs(names)))

    def close(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


_GENERATOR: Slave | None = None


def generator_values(amplitude: float, names: Iterable[str] = PLANT_TIME_CONSTANTS,
                     **options: float) -> dict[str, float]:
    """Values the generator FMU calculates for a saccade (by default the plant's time
    constants), read after its initialization with ``amplitude`` and ``options`` (onset,
    pulse_width, pulse_max, antagonist_floor, N0)."""
    global _GENERATOR
    if _GENERATOR is None:
        _GENERATOR = Slave(GENERATOR_FMU, "generator_values")
        atexit.register(_GENERATOR.close)      # frees the instance, removes its unzip dir
    names = list(names)
    _GENERATOR.start({"amplitude": amplitude, **options})
    values = dict(zip(names, _GENERATOR.get(names)))
    _GENERATOR.fmu.terminate()
    return values


def coupled_parameters(amplitude: float, **options: float) -> dict[str, float]:
    """The system parameters of saccade.ssp (and of its container FMU) for one saccade:
    the generator's parameters and the plant's time constants that the generator calculates
    for them."""
    values = {"amplitude": float(amplitude), **{k: float(v) for k, v in options.items()}}
    values.update(generator_values(amplitude, **options))
    return values


# ----------------------------------------------------------------------------------------
# fmpy's SSP runner
# ----------------------------------------------------------------------------------------

def ssp_parameter_set(amplitude: float, plant: Mapping[str, float] | None = None,
                      **options: float):
    """fmpy ParameterSet for simulate_ssp: fmpy's runner ignores the SSD's parameter
    connections and bindings and applies only the set it is given, by element-qualified name
    (``generator.amplitude``, ``eye.tau1_act``). ``plant`` adds further eye parameters."""
    from fmpy.ssp.ssd import Parameter, ParameterSet

    values = coupled_parameters(amplitude, **options)
    parameters = [Parameter(name=f"generator.{k}", type="Real", value=v)
                  for k, v in values.items() if k in GENERATOR_PARAMETERS]
    parameters += [Parameter(name=f"eye.{k}", type="Real", value=v)
                   for k, v in values.items() if k in PLANT_TIME_CONSTANTS]
    parameters += [Parameter(name=f"eye.{k}", type="Real", value=float(v))
                   for k, v in (plant or {}).items()]
    return ParameterSet(name="saccade", parameters=parameters)


def simulate_ssp_saccade(amplitude: float = 10.0, step_size: float = 1e-3,
                         stop_time: float = 0.3, warmup: float = 1.0,
                         ssp: Path = SSP_FILE, **options: float) -> np.ndarray:
    """One coupled saccade through fmpy's SSP runner.

    What that runner does at the connection: every step it first steps every FMU, then copies
    each output to the inputs connected to it, so the plant's step from t uses the
    generator's output at t (its value after the previous step): a zero-order hold, as when
    the plant is driven directly. But the runner starts every connector at 0.0 and does not
    read the outputs after initialization, so the plant's first step sees N1 = N2 = 0; and each
    result row is labelled with the start time of its step while holding the values at its
    end. This function starts ``warmup`` seconds before 0 (the rest before the saccade absorbs
    the zero-drive first step), relabels the rows with the time of their values, and returns
    only t >= 0.
    """
    from fmpy.ssp.simulation import simulate_ssp

    result = simulate_ssp(str(_require(ssp)), start_time=-warmup, stop_time=stop_time,
                          step_size=step_size,
                          parameter_set=ssp_parameter_set(amplitude, **options))
    result = result.copy()
    result["time"] = result["time"] + step_size
    keep = (result["time"] > -1e-9) & (result["time"] < stop_time + 1e-9)
    out = result[keep]
    out["time"] = np.round(out["time"] / step_size) * step_size
    return out


# ----------------------------------------------------------------------------------------
# fmu-manipulation-toolbox's container
# ----------------------------------------------------------------------------------------

def build_container(out_dir: Path, step_size: float = 1e-3, ssp: Path = SSP_FILE) -> Path:
    """Turns saccade.ssp into one FMU with fmucontainer (in this process) and returns its path.
    The container's internal step is fixed here (``step_size``)."""
    from fmu_manipulation_toolbox.assembly import Assembly

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    shutil.copy(_require(ssp), out_dir / "saccade.ssp")
    assembly = Assembly("saccade.ssp", default_step_size=step_size, fmu_directory=out_dir)
    assembly.make_fmu()
    return out_dir / "saccade.fmu"


def run_container(container: Slave, amplitude: float, stop_time: float = 0.3,
                  step_size: float = 1e-3, **options: float) -> np.ndarray:
    """One saccade through a container FMU instance (``Slave(build_container(...))``)."""
    container.start(coupled_parameters(amplitude, **options))
    return _record(lambda t, h: container.fmu.doStep(t, h), lambda: container.get(OUTPUTS),
                   stop_time, step_size)


def _record(step, read, stop_time: float, step_size: float) -> np.ndarray:
    n = int(round(stop_time / step_size))
    rows = np.empty((n + 1, 1 + len(OUTPUTS)))
    rows[0] = [0.0, *read()]
    for k in range(n):
        step(k * step_size, step_size)
        rows[k + 1] = [(k + 1) * step_size, *read()]
    return np.rec.fromarrays(rows.T, names=["time", *OUTPUTS])


# ----------------------------------------------------------------------------------------
# A master in this process (many saccades, one process)
# ----------------------------------------------------------------------------------------

class CoupledSaccade:
    """Generator and eye instances coupled by a fixed-step master in this process.

    Each step it reads the generator's N1, N2 at the communication point t, sets them as the
    eye's inputs, and steps both from t (zero-order hold: the same as driving the eye directly
    with the pulse-step). It sets the plant's time constants to the generator's calculated
    values before initializing the eye. The instances are reused (fmi2Reset) for every saccade.
    """

    def __init__(self, eye: Path = EYE_FMU, generator: Path = GENERATOR_FMU):
        self.generator = Slave(generator, "generator")
        self.eye = Slave(eye, "eye")
        self._drives = self.generator.refs(["N1", "N2"])
        self._inputs = self.eye.refs(["N1", "N2"])
        self._outputs = self.eye.refs(OUTPUTS)

    def run(self, amplitude: float, stop_time: float = 0.3, step_size: float = 1e-4,
            plant: Mapping[str, float] | None = None, **options: float) -> np.ndarray:
        """One saccade; ``options`` are generator parameters, ``plant`` eye parameters
        (e.g. ``{"Bm": 0.0, "B": 0.006}``). Returns a record array: time and OUTPUTS."""
        self.generator.start({"amplitude": amplitude, **options})
        taus = dict(zip(PLANT_TIME_CONSTANTS, self.generator.get(PLANT_TIME_CONSTANTS)))
        self.eye.start({**taus, **(plant or {})})
        gen, eye = self.generator.fmu, self.eye.fmu

        def step(t, h):
            eye.setReal(self._inputs, gen.getReal(self._drives))
            gen.doStep(t, h)
            eye.doStep(t, h)

        eye.setReal(self._inputs, gen.getReal(self._drives))
        result = _record(step, lambda: eye.getReal(self._outputs), stop_time, step_size)
        gen.terminate()
        eye.terminate()
        return result

    def close(self):
        self.generator.close()
        self.eye.close()


def plant_directly(segments, taus: Mapping[str, float], stop_time: float = 0.3,
                   step_size: float = 1e-3, plant: Mapping[str, float] | None = None):
    """The eye FMU alone, driven by a piecewise-constant table (``reference.Segments``) through
    fmpy's input mechanism, with the given time constants: what the coupled system must
    reproduce."""
    from fmpy import simulate_fmu

    rows = []
    for k, t in enumerate(segments.t):
        if k > 0:
            rows.append((t, segments.N1[k - 1], segments.N2[k - 1]))
        rows.append((t, segments.N1[k], segments.N2[k]))
    rows.append((stop_time, segments.N1[-1], segments.N2[-1]))
    signals = np.array(rows, dtype=[("time", float), ("N1", float), ("N2", float)])
    return simulate_fmu(str(_require(EYE_FMU)), input=signals, output=list(OUTPUTS),
                        start_values={**taus, **(plant or {})}, stop_time=stop_time,
                        output_interval=step_size)
