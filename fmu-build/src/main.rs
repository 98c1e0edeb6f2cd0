//! fmu-build: builds every FMU of the workspace into `target/fmu/`.
//!
//! For each FMU it builds the cdylib in release, generates modelDescription.xml from the FMU's
//! variable table (the FMU crate's `<id>-model-description` binary, which uses the quick-xml
//! writer of the `fmi2` crate), checks it against the committed copy in `modelDescription/`
//! (or updates that copy with `--update-model-description`), and zips the .fmu (deflate only).
//! It then writes the coupled system `saccade.ssp` (SSP 1.0: the saccade generator driving the
//! plant, see [`ssp`]) and the demo's input file, the seed's 10 deg pulse-step for fmpy's
//! `--input-file` (printed by the generator crate's `saccade-generator-input-csv`, so that the
//! pulse-step law has one copy, in the generator crate).
//!
//! The FMU crates are run as separate binaries rather than linked in, because each of them
//! exports the same fmi2* symbols and two of them cannot be linked into one executable.

mod ssp;

use std::error::Error;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

type Result<T> = std::result::Result<T, Box<dyn Error>>;

/// One FMU of the workspace.
struct Fmu {
    /// Cargo package name.
    package: &'static str,
    /// modelIdentifier (file name of the shared library inside the FMU).
    model_identifier: &'static str,
    /// The binary that prints modelDescription.xml.
    description_binary: &'static str,
    /// Further binaries of the crate that fmu-build runs.
    tool_binaries: &'static [&'static str],
}

const EYE: Fmu = Fmu {
    package: "eye",
    model_identifier: "eye",
    description_binary: "eye-model-description",
    tool_binaries: &[],
};

const GENERATOR: Fmu = Fmu {
    package: "saccade-generator",
    model_identifier: "saccade_generator",
    description_binary: "saccade-generator-model-description",
    tool_binaries: &[INPUT_CSV_BINARY],
};

const FMUS: &[Fmu] = &[EYE, GENERATOR];

/// The generator crate's binary that prints a pulse-step as an fmpy input file.
const INPUT_CSV_BINARY: &str = "saccade-generator-input-csv";

/// The demo saccade (README, tests): amplitude, onset and stop time.
const DEMO_AMPLITUDE: f64 = 10.0;
const DEMO_ONSET: f64 = 0.05;
const DEMO_STOP: f64 = 0.5;

/// DefaultExperiment stop time of the coupled system, s: the FMUs' (both stop at 0.5 s).
const SSP_STOP: f64 = DEMO_STOP;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-build lives one level below the workspace root")
        .to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

fn run(command: &mut Command) -> Result<Vec<u8>> {
    let output = command.output()?;
    if !output.status.success() {
        return Err(format!(
            "{command:?} failed ({}):\n{}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        )
        .into());
    }
    Ok(output.stdout)
}

fn build(root: &Path, fmu: &Fmu) -> Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .current_dir(root)
        .args(["build", "--release", "-p", fmu.package, "--lib", "--bin"])
        .arg(fmu.description_binary);
    for binary in fmu.tool_binaries {
        command.args(["--bin", binary]);
    }
    let status = command.status()?;
    if !status.success() {
        return Err(format!("building {} failed", fmu.package).into());
    }
    Ok(())
}

fn model_description(root: &Path, target: &Path, fmu: &Fmu, update: bool) -> Result<Vec<u8>> {
    let generated = run(&mut Command::new(
        target.join("release").join(fmu.description_binary),
    ))?;
    let committed_path = root
        .join("modelDescription")
        .join(format!("{}.xml", fmu.model_identifier));
    let committed = fs::read(&committed_path).unwrap_or_default();
    if committed != generated {
        if update {
            fs::write(&committed_path, &generated)?;
            println!("updated {}", committed_path.display());
        } else {
            return Err(format!(
                "{} is out of date with the variable table of {}; rerun with \
                 --update-model-description and commit the change",
                committed_path.display(),
                fmu.package
            )
            .into());
        }
    }
    Ok(generated)
}

fn documentation(fmu: &Fmu) -> String {
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title></head><body>\n\
         <h1>{id}</h1>\n<p>Built by oculomotor-fmu {version}. The model, its variables and how it \
         departs from the printed paper are described in the project's README.md and \
         docs/model.md.</p>\n</body></html>\n",
        id = fmu.model_identifier,
        version = env!("CARGO_PKG_VERSION"),
    )
}

fn package(target: &Path, fmu: &Fmu, description: &[u8]) -> Result<PathBuf> {
    let library = target
        .join("release")
        .join(format!("lib{}.so", fmu.package.replace('-', "_")));
    let binary = fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))?;
    let out_dir = target.join("fmu");
    fs::create_dir_all(&out_dir)?;
    let path = out_dir.join(format!("{}.fmu", fmu.model_identifier));
    let mut zip = zip::ZipWriter::new(fs::File::create(&path)?);
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(description)?;
    zip.start_file(
        format!("binaries/linux64/{}.so", fmu.model_identifier),
        options.unix_permissions(0o755),
    )?;
    zip.write_all(&binary)?;
    zip.start_file("documentation/index.html", options)?;
    zip.write_all(documentation(fmu).as_bytes())?;
    zip.finish()?;
    Ok(path)
}

fn main() -> Result<()> {
    let update = std::env::args().any(|a| a == "--update-model-description");
    let root = workspace_root();
    let target = target_dir(&root);
    let mut packaged = Vec::new();
    for fmu in FMUS {
        build(&root, fmu)?;
        let description = model_description(&root, &target, fmu, update)?;
        let path = package(&target, fmu, &description)?;
        println!("wrote {}", path.display());
        packaged.push((fmu.model_identifier, fs::read(&path)?));
    }

    let ssp_path = target.join("fmu").join(format!("{}.ssp", ssp::SYSTEM_NAME));
    ssp::write_archive(
        fs::File::create(&ssp_path)?,
        &ssp::system_structure(SSP_STOP),
        &packaged,
    )?;
    println!("wrote {}", ssp_path.display());

    let input = target.join("fmu").join("saccade_10deg_input.csv");
    let csv = run(
        Command::new(target.join("release").join(INPUT_CSV_BINARY)).args([
            DEMO_AMPLITUDE.to_string(),
            DEMO_ONSET.to_string(),
            DEMO_STOP.to_string(),
        ]),
    )?;
    fs::write(&input, csv)?;
    println!(
        "wrote {} ({DEMO_AMPLITUDE} deg pulse-step at t = {DEMO_ONSET} s; drive the plant with \
         the time constants that the generator calculates for it)",
        input.display()
    );
    Ok(())
}
