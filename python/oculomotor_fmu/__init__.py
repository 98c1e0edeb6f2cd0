"""Coupled saccades through the oculomotor FMUs: saccade_generator.fmu driving eye.fmu.

Modules: ``fmus`` (where the FMUs are), ``parameters`` (the FMUs' parameters as their
modelDescription.xml declares them), ``master`` (the in-process coupling master), ``ssp``
(saccade.ssp: binding parameters, libcosim, fmpy's runner, fmucontainer), ``metrics``
(saccade metrics), and one module per subcommand of the console script ``oculomotor-fmu``
(``cli``): ``saccade`` (one saccade: CSV, PNG, printed metrics), ``figures`` (the seed's
figures and the main sequence), ``sweep`` (parameter grids on Dask), ``ssp_command`` (an SSP
with one saccade's parameters bound).
"""

__version__ = "0.1.0"
