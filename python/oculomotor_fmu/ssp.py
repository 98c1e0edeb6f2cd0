"""saccade.ssp and the SSP tools that run it.

``bind_saccade``          a copy of the SSP with the parameters of one saccade bound on its
                          components (ParameterBindings): the amplitude, further generator and
                          plant parameters, and the plant's time constants that the generator
                          calculates for them. Any SSP tool runs that copy as it is.
``simulate_libcosim``     an SSP through libcosim (Open Simulation Platform, libcosimpy), as
                          it is: its bindings, its fixed-step annotation.
``simulate_ssp_saccade``  the SSP with fmpy's SSP runner (fmpy.ssp.simulation.simulate_ssp),
                          which ignores bindings and takes a parameter set instead, with the two
                          corrections that runner needs (see its docstring).
``build_container``       fmu-manipulation-toolbox's fmucontainer: the SSP's FMUs and
                          connections as one FMU that exposes every parameter.
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping
from xml.etree import ElementTree as ET

import numpy as np

from .fmus import FmuFiles, require
from .master import coupled_parameters
from .parameters import ParameterError, ParameterSpace

SSD = "SystemStructure.ssd"

#: What the runners return of the plant (besides time): its outputs and its two drives.
PLANT_SIGNALS = ("theta", "theta_dot", "F_t1", "F_t2", "a1", "a2", "N1", "N2")
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
      "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations"}
for _prefix, _uri in NS.items():
    ET.register_namespace(_prefix, _uri)

#: ssv element and connector type of each FMI type. Enumerations are bound by their item's
#: integer value (ssv:Integer): libcosim aborts the process on an ssv:Enumeration value.
_SSV_TYPE = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean",
             "Enumeration": "Integer", "String": "String"}


def _q(prefixed: str) -> str:
    prefix, name = prefixed.split(":")
    return f"{{{NS[prefix]}}}{name}"


@dataclass
class System:
    """What an SSD says: components (name -> FMU path in the archive), connections
    (start element, connector, end element, connector), the values bound on each component
    (element -> name -> value text), the DefaultExperiment and the OSP base step."""

    components: dict[str, str] = field(default_factory=dict)
    connections: list[tuple[str | None, str, str | None, str]] = field(default_factory=list)
    bindings: dict[str, dict[str, str]] = field(default_factory=dict)
    start_time: float = 0.0
    stop_time: float | None = None
    base_step: float | None = None


def read_system(ssp: Path) -> System:
    with zipfile.ZipFile(require(ssp)) as z:
        root = ET.fromstring(z.read(SSD))
    system = System()
    for component in root.iter(_q("ssd:Component")):
        name = component.get("name")
        system.components[name] = component.get("source")
        values = system.bindings.setdefault(name, {})
        for parameter in component.iterfind("ssd:ParameterBindings/ssd:ParameterBinding/"
                                            "ssd:ParameterValues/ssv:ParameterSet/"
                                            "ssv:Parameters/ssv:Parameter", NS):
            value = next(iter(parameter))
            values[parameter.get("name")] = value.get("value")
    for c in root.iter(_q("ssd:Connection")):
        system.connections.append((c.get("startElement"), c.get("startConnector"),
                                   c.get("endElement"), c.get("endConnector")))
    experiment = root.find("ssd:DefaultExperiment", NS)
    if experiment is not None:
        system.start_time = float(experiment.get("startTime", 0.0))
        if experiment.get("stopTime") is not None:
            system.stop_time = float(experiment.get("stopTime"))
        fixed = experiment.find(".//osp:FixedStepAlgorithm", NS)
        if fixed is not None:
            system.base_step = float(fixed.get("baseStepSize"))
    return system


# ----------------------------------------------------------------------------------------
# Binding parameters
# ----------------------------------------------------------------------------------------

def _value_text(parameter, value) -> str:
    if parameter.type == "Boolean":
        return "true" if parameter.to_fmi(value) else "false"
    if parameter.type == "Real":
        return repr(float(value))
    return str(parameter.to_fmi(value))


def rebind(ssp_in: Path, ssp_out: Path, values: Mapping[str, object],
           space: ParameterSpace) -> Path:
    """Writes a copy of ``ssp_in`` whose components bind ``values`` (``element.name`` ->
    value, checked against the FMUs' declarations), added to what they bind already. Each
    bound parameter gets a connector of kind parameter if it has none."""
    by_element: dict[str, dict] = {}
    for qualified, value in values.items():
        parameter = space.resolve(qualified)
        if parameter.type in ("Real", "Integer"):
            parameter.check(parameter.to_fmi(value))
        by_element.setdefault(parameter.fmu, {})[parameter.name] = (parameter, value)
    with zipfile.ZipFile(require(ssp_in)) as z:
        entries = {info.filename: (info, z.read(info.filename)) for info in z.infolist()}
    root = ET.fromstring(entries[SSD][1])
    units = {u.get("name") for u in root.iter(_q("ssc:Unit"))}
    for component in root.iter(_q("ssd:Component")):
        new = by_element.pop(component.get("name"), None)
        if new:
            _bind(component, new, units)
    if by_element:
        raise ParameterError(f"{ssp_in} has no component {', '.join(sorted(by_element))}")
    ssd = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
    ssp_out = Path(ssp_out)
    ssp_out.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(ssp_out, "w") as z:
        for name, (info, data) in entries.items():
            z.writestr(info, ssd if name == SSD else data)
    return ssp_out


def _bind(component: ET.Element, new: Mapping[str, tuple], units: set[str]) -> None:
    connectors = component.find("ssd:Connectors", NS)
    if connectors is None:
        connectors = ET.Element(_q("ssd:Connectors"))
        component.insert(0, connectors)
    have = {c.get("name") for c in connectors}
    bindings = component.find("ssd:ParameterBindings", NS)
    parameters = component.find("ssd:ParameterBindings/ssd:ParameterBinding/"
                                "ssd:ParameterValues/ssv:ParameterSet/ssv:Parameters", NS)
    if parameters is None:
        if bindings is not None:
            component.remove(bindings)
        bindings = ET.Element(_q("ssd:ParameterBindings"))
        component.insert(list(component).index(connectors) + 1, bindings)
        values = ET.SubElement(ET.SubElement(bindings, _q("ssd:ParameterBinding")),
                               _q("ssd:ParameterValues"))
        parameter_set = ET.SubElement(values, _q("ssv:ParameterSet"),
                                      {"version": "1.0", "name": component.get("name")})
        parameters = ET.SubElement(parameter_set, _q("ssv:Parameters"))
    bound = {p.get("name"): p for p in parameters}
    for name, (parameter, value) in new.items():
        kind = _SSV_TYPE[parameter.type]
        attributes = {"value": _value_text(parameter, value)}
        if parameter.type == "Real" and parameter.unit in units:
            attributes["unit"] = parameter.unit
        if name in bound:
            element = bound[name]
            for child in list(element):
                element.remove(child)
        else:
            element = ET.SubElement(parameters, _q("ssv:Parameter"), {"name": name})
        ET.SubElement(element, _q(f"ssv:{kind}"), attributes)
        if name not in have and parameter.type != "Enumeration":
            connector = ET.SubElement(connectors, _q("ssd:Connector"),
                                      {"name": name, "kind": "parameter"})
            ET.SubElement(connector, _q(f"ssc:{kind}"),
                          {"unit": attributes["unit"]} if "unit" in attributes else {})


def bind_saccade(fmus: FmuFiles, ssp_out: Path, amplitude: float,
                 plant: Mapping[str, object] | None = None, ssp: Path | None = None,
                 **options) -> Path:
    """A copy of the SSP (default the fmu directory's) for one saccade: the generator's
    ``amplitude`` and ``options``, the plant's ``plant`` values, and the plant's time constants
    that the generator calculates (``plant`` values win)."""
    values = coupled_parameters(fmus, amplitude, **options)
    values.update({f"eye.{k}": v for k, v in (plant or {}).items()})
    return rebind(ssp or fmus.ssp, ssp_out, values, ParameterSpace.of(fmus))


# ----------------------------------------------------------------------------------------
# libcosim
# ----------------------------------------------------------------------------------------

#: What simulate_libcosim records by default: (element, variable, column). The drives are read
#: at the generator: what the plant receives on the step that starts at each row's time (the
#: plant's own inputs are sampled before libcosim transfers the new values).
LIBCOSIM_SIGNALS = tuple(("eye", n, n) for n in PLANT_SIGNALS[:6]) + \
    (("generator", "N1", "N1"), ("generator", "N2", "N2"))


def simulate_libcosim(ssp: Path, stop_time: float | None = None,
                      signals: tuple[tuple[str, str, str], ...] = LIBCOSIM_SIGNALS
                      ) -> np.ndarray:
    """Runs the SSP with libcosim as it is (its bindings, its DefaultExperiment and OSP
    fixed-step algorithm) and returns the Real ``signals`` (element, variable, column) at
    every step from the start to the stop time (default the DefaultExperiment's): a record
    array with ``time`` and the columns."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    system = read_system(ssp)
    stop_time = stop_time if stop_time is not None else system.stop_time
    if system.base_step is None or stop_time is None:
        raise ValueError(f"{ssp}: no OSP FixedStepAlgorithm or no stop time")
    n = int(round((stop_time - system.start_time) / system.base_step))
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(ssp))
    series = CosimObserver.create_time_series(buffer_size=n + 10)
    last = CosimObserver.create_last_value()
    execution.add_observer(series)
    execution.add_observer(last)
    where = []
    for element, name, _ in signals:
        index = execution.slave_index_from_instance_name(element)
        refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
        where.append((index, refs[name]))
        series.start_time_series(index, refs[name], CosimVariableType.REAL)
    step_ns = int(round(system.base_step * 1e9))
    execution.simulate_until(int(round(system.start_time * 1e9)) + n * step_ns)
    columns = []
    for index, ref in where:   # samples at steps 0 .. n-1; the last-value observer has step n
        times, steps, values = series.time_series_real_samples(index, ref, from_step=0,
                                                               sample_count=n + 1)
        if list(steps) != list(range(n)):
            raise RuntimeError(f"libcosim recorded steps {steps[:3]}...{steps[-3:]}")
        columns.append(np.r_[values, last.last_real_values(index, [ref])])
    time = system.start_time + np.arange(n + 1) * system.base_step
    execution.stop()
    return np.rec.fromarrays([time, *columns], names=["time", *(c for *_, c in signals)])


# ----------------------------------------------------------------------------------------
# fmpy's SSP runner
# ----------------------------------------------------------------------------------------

def ssp_parameter_set(fmus: FmuFiles, amplitude: float, plant: Mapping[str, object] | None = None,
                      **options):
    """fmpy ParameterSet for simulate_ssp: fmpy's runner ignores the SSD's parameter
    bindings and applies only the set it is given, by element-qualified name
    (``generator.amplitude``, ``eye.tau1_act``). ``plant`` adds further eye parameters."""
    from fmpy.ssp.ssd import Parameter, ParameterSet

    space = ParameterSpace.of(fmus)
    values = coupled_parameters(fmus, amplitude, **options)
    values.update({f"eye.{k}": v for k, v in (plant or {}).items()})
    parameters = []
    for name, value in values.items():
        declared = space.resolve(name)
        kind = "Integer" if declared.type == "Enumeration" else declared.type
        parameters.append(Parameter(name=name, type=kind, value=declared.to_fmi(value)))
    return ParameterSet(name="saccade", parameters=parameters)


def simulate_ssp_saccade(fmus: FmuFiles, amplitude: float = 10.0, step_size: float = 1e-3,
                         stop_time: float = 0.3, warmup: float = 1.0,
                         ssp: Path | None = None, plant: Mapping[str, object] | None = None,
                         **options) -> np.ndarray:
    """One coupled saccade through fmpy's SSP runner (``ssp``: default the fmu directory's).

    What that runner does at the connection: every step it first steps every FMU, then copies
    each output to the inputs connected to it, so the plant's step from t uses the
    generator's output at t (its value after the previous step): a zero-order hold, as when
    the plant is driven directly. But the runner starts every connector at 0.0 and does not
    read the outputs after initialization, so the plant's first step sees N1 = N2 = 0; and each
    result row is labelled with the start time of its step while holding the values at its
    end. This function starts ``warmup`` seconds before 0 (the rest before the saccade absorbs
    the zero-drive first step), relabels the rows with the time of their values, and returns
    only t >= 0. ``options`` are generator parameters, ``plant`` eye parameters. Returns a
    record array: time and PLANT_SIGNALS (N1, N2: the drives the plant receives on the step
    that starts at each row's time).
    """
    from fmpy.ssp.simulation import simulate_ssp

    result = simulate_ssp(str(require(ssp or fmus.ssp)), start_time=-warmup,
                          stop_time=stop_time, step_size=step_size,
                          parameter_set=ssp_parameter_set(fmus, amplitude, plant,
                                                          **options))
    result = result.copy()
    result["time"] = result["time"] + step_size
    keep = (result["time"] > -1e-9) & (result["time"] < stop_time + 1e-9)
    out = result[keep]
    time = np.round(out["time"] / step_size) * step_size
    return np.rec.fromarrays([time, *(out[f"eye.{n}"] for n in PLANT_SIGNALS)],
                             names=["time", *PLANT_SIGNALS])


# ----------------------------------------------------------------------------------------
# fmu-manipulation-toolbox's container
# ----------------------------------------------------------------------------------------

def container_description(ssp: Path, out_dir: Path, step_size: float = 1e-3) -> Path:
    """fmucontainer's JSON description of the SSP's FMUs and connections (written with the
    FMUs into ``out_dir``), exposing every parameter (as ``<fmu file stem>.<name>``) and every
    unconnected output: fmucontainer applies no SSP bindings and, for an SSP, exposes only
    what connections to the system's own connectors name, which strict SSP importers refuse."""
    system = read_system(ssp)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {}
    with zipfile.ZipFile(ssp) as z:
        for name, source in system.components.items():
            files[name] = Path(source).name
            (out_dir / files[name]).write_bytes(z.read(source))
    links = [[files[a], ca, files[b], cb] for a, ca, b, cb in system.connections]
    description = {"name": f"{Path(ssp).stem}.fmu", "step_size": step_size,
                   "auto_parameter": True, "auto_output": True, "auto_input": False,
                   "auto_link": False, "fmu": list(files.values()), "link": links}
    path = out_dir / f"{Path(ssp).stem}.json"
    path.write_text(json.dumps(description, indent=1))
    return path


def build_container(ssp: Path, out_dir: Path, step_size: float = 1e-3) -> Path:
    """The container FMU of the SSP (fmucontainer in this process), in ``out_dir``."""
    from fmu_manipulation_toolbox.assembly import Assembly

    description = container_description(ssp, out_dir, step_size)
    Assembly(description.name, fmu_directory=Path(out_dir)).make_fmu()
    return Path(out_dir) / f"{description.stem}.fmu"
