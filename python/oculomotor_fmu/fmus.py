"""Where the FMUs are: the directory that `cargo run --release -p fmu-build` writes
(``target/fmu`` of the repository) holds the FMI 2.0 ``eye.fmu``, ``saccade_generator.fmu``
and ``saccade.ssp``, and its subdirectory ``fmi3`` the FMI 3.0 ``eye.fmu`` and
``saccade_generator.fmu`` (the same binaries, which export both APIs)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

#: The default of every subcommand's --fmu-dir (relative to the working directory).
DEFAULT_FMU_DIR = Path("target") / "fmu"

#: The FMI versions the tools run (--fmi), and the subdirectory of --fmu-dir of each.
FMI_VERSIONS = (2, 3)
FMI_SUBDIRECTORY = {2: "", 3: "fmi3"}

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
    def at(cls, directory: Path | str = DEFAULT_FMU_DIR, ssp: bool = False,
           fmi: int = 2) -> "FmuFiles":
        """The files of FMI version ``fmi`` in fmu-build's output ``directory`` (FMI 3.0:
        its subdirectory ``fmi3``), checked: the two FMUs (and the SSP if ``ssp``) must
        exist, else MissingFmuError."""
        files = cls(fmu_directory(directory, fmi))
        require(files.eye)
        require(files.generator)
        if ssp:
            require(files.ssp)
        return files


def fmu_directory(directory: Path | str = DEFAULT_FMU_DIR, fmi: int = 2) -> Path:
    """Where fmu-build's output ``directory`` holds the FMUs of FMI version ``fmi``."""
    if fmi not in FMI_SUBDIRECTORY:
        raise ValueError(f"FMI version {fmi!r}: the FMUs are FMI 2.0 or 3.0 (2 or 3)")
    return Path(directory) / FMI_SUBDIRECTORY[fmi]


def add_fmi_argument(p) -> None:
    """The --fmi option of a subcommand (argparse parser ``p``)."""
    p.add_argument("--fmi", type=int, choices=FMI_VERSIONS, default=2,
                   help="FMI version of the FMUs to run: 2 (default, FMU_DIR/*.fmu) or 3 "
                        "(FMU_DIR/fmi3/*.fmu, as fmu-build writes them)")


def default_stop_time(fmu_path: Path) -> float:
    """The DefaultExperiment stopTime of an FMU's modelDescription.xml, s."""
    from fmpy import read_model_description

    return float(read_model_description(str(require(fmu_path))).defaultExperiment.stopTime)
