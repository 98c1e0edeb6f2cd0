"""Where the FMUs are: the directory that `cargo run --release -p fmu-build` writes
(``target/fmu`` of the repository) holds ``eye.fmu``, ``saccade_generator.fmu`` and
``saccade.ssp``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

#: The default of every subcommand's --fmu-dir (relative to the working directory).
DEFAULT_FMU_DIR = Path("target") / "fmu"

#: The command that builds the FMUs, named in every "missing FMU" message.
BUILD_COMMAND = "cargo run --release -p fmu-build"


class MissingFmuError(FileNotFoundError):
    """An FMU file (or the SSP) is not where it should be; the message names the build command."""


def require(path: Path) -> Path:
    """``path`` if it is a file, else MissingFmuError naming the build command."""
    path = Path(path)
    if not path.is_file():
        raise MissingFmuError(
            f"{path} not found: build the FMUs with `{BUILD_COMMAND}` in the oculomotor-fmu "
            f"repository (it writes target/fmu), or point --fmu-dir at the directory that "
            f"holds them")
    return path


@dataclass(frozen=True)
class FmuFiles:
    """The files of one fmu-build output directory."""

    directory: Path

    @property
    def eye(self) -> Path:
        return self.directory / "eye.fmu"

    @property
    def generator(self) -> Path:
        return self.directory / "saccade_generator.fmu"

    @property
    def ssp(self) -> Path:
        return self.directory / "saccade.ssp"

    @classmethod
    def at(cls, directory: Path | str = DEFAULT_FMU_DIR, ssp: bool = False) -> "FmuFiles":
        """The files in ``directory``, checked: the two FMUs (and the SSP if ``ssp``) must
        exist, else MissingFmuError."""
        files = cls(Path(directory))
        require(files.eye)
        require(files.generator)
        if ssp:
            require(files.ssp)
        return files


def default_stop_time(fmu_path: Path) -> float:
    """The DefaultExperiment stopTime of an FMU's modelDescription.xml, s."""
    from fmpy import read_model_description

    return float(read_model_description(str(require(fmu_path))).defaultExperiment.stopTime)
