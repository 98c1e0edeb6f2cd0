"""The FMI 3.0 modelDescription.xml of every packaged FMU (target/fmu/fmi3/*.fmu): valid by
fmpy's schema and rule checks, and describing the same variables as the FMI 2.0 FMU of the
same model (both are generated from one variable table; this reads them back as a tool does)."""

from __future__ import annotations

import pytest

from conftest import BUILD_HINT, FMU_DIR

MODELS = ["eye", "saccade_generator", "decay"]

# FMI 3.0 type names of the FMI 2.0 ones that the FMUs use.
FMI3_TYPE = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean",
             "Enumeration": "Enumeration"}


def packaged(path) -> str:
    if not path.is_file():
        pytest.fail(f"{path} is missing: {BUILD_HINT}", pytrace=False)
    return str(path)


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_fmu_passes_fmpy_validation(model):
    from fmpy.validation import validate_fmu
    assert validate_fmu(packaged(FMU_DIR / "fmi3" / f"{model}.fmu")) == []


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_description_declares_the_fmi2_variables(model):
    from fmpy import read_model_description
    fmi2 = read_model_description(packaged(FMU_DIR / f"{model}.fmu"))
    fmi3 = read_model_description(packaged(FMU_DIR / "fmi3" / f"{model}.fmu"))
    assert fmi3.fmiVersion == "3.0"
    assert fmi3.instantiationToken == fmi2.guid
    time, *variables = fmi3.modelVariables
    assert (time.name, time.valueReference, time.causality) == ("time", 0, "independent")

    def facts(v, type_name):
        return (v.name, v.valueReference, type_name, v.causality, v.variability, v.unit,
                v.start, v.min, v.max, v.declaredType.name if v.declaredType else None)

    assert [facts(v, v.type) for v in variables] == \
        [facts(v, FMI3_TYPE[v.type]) for v in fmi2.modelVariables]
    assert [u.name for u in fmi3.unitDefinitions] == [u.name for u in fmi2.unitDefinitions]
    derivatives3 = {v.name: v.derivative.name for v in variables if v.derivative}
    derivatives2 = {v.name: v.derivative.name for v in fmi2.modelVariables if v.derivative}
    assert derivatives3 == derivatives2
    for unknowns in ("outputs", "derivatives", "initialUnknowns"):
        assert [u.variable.name for u in getattr(fmi3, unknowns)] == \
            [u.variable.name for u in getattr(fmi2, unknowns)], unknowns
    assert (fmi3.modelExchange is None) == (fmi2.modelExchange is None)
