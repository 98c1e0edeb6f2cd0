"""Coupled saccades through the oculomotor FMUs: saccade_generator.fmu driving eye.fmu.

Modules: ``fmus`` (where the FMUs are), ``parameters`` (the FMUs' parameters as their
modelDescription.xml declares them), ``master`` (the in-process coupling master), ``ssp``
(saccade.ssp: binding parameters, libcosim, fmpy's runner, fmucontainer), ``metrics``
(saccade metrics), and one module per subcommand of the console script ``oculomotor-fmu``
(``cli``): ``saccade`` (one saccade: CSV, PNG, printed metrics), ``figures`` (the seed's
figures and the main sequence), ``sweep`` (parameter grids on Dask), ``ssp_command`` (an SSP
with one saccade's parameters bound).

``fmu_path("eye", fmi=2)`` is the path of an FMU packaged in the wheel
(scripts/build-wheel.sh), ``packaged_fmu_dir()`` the directory of them all.
"""

__version__ = "0.1.0"

from .fmus import fmu_path, packaged_fmu_dir  # noqa: E402  (the packaged FMUs of a wheel)

__all__ = ["fmu_path", "packaged_fmu_dir", "__version__"]
