"""Writes a copy of saccade.ssp with the parameters of one saccade bound on its components
(ParameterBindings): the amplitude, any --set values, and the plant's activation time
constants that the generator calculates for them. Every connection of the SSP joins two
components, so strict importers (libcosim) and lenient ones (fmpy's runner, with its own
parameter set) load it as it is.

  oculomotor-fmu ssp --amplitude 25 --set pulse_max=250 --output saccade_25deg.ssp
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .fmus import FmuFiles
from .parameters import ParameterSpace
from .saccade import add_saccade_arguments, saccade_settings

NAME = "ssp"
HELP = "write saccade.ssp with one saccade's parameters bound, for any SSP tool"


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_saccade_arguments(p)
    p.add_argument("--output", type=Path, required=True, metavar="FILE.ssp",
                   help="the SSP to write: a copy of FMU_DIR/saccade.ssp (its FMUs inside) "
                        "with this saccade's parameters bound")


def run(args) -> int:
    from .ssp import bind_saccade, read_system

    fmus = FmuFiles.at(args.fmu_dir, ssp=True)
    amplitude, options, plant = saccade_settings(fmus, args)
    path = bind_saccade(fmus, args.output, amplitude, plant, **options)
    enumerations = sorted(p.qualified for p in ParameterSpace.of(fmus).enumerations()
                          if p.name in (options if p.fmu == "generator" else plant))
    if enumerations:
        print(f"note: {', '.join(enumerations)} bound as ssv:Integer (the item's value); "
              "libcosim ignores FMI 2.0 Enumeration variables and runs without them",
              file=sys.stderr)
    bound = read_system(path).bindings
    print(f"wrote {path}: " + "; ".join(
        f"{element}: " + ", ".join(f"{k} = {v}" for k, v in values.items())
        for element, values in bound.items()))
    return 0
