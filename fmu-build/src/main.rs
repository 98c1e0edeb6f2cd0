//! fmu-build: builds every FMU of the workspace into `target/fmu/` (FMI 2.0) and
//! `target/fmu/fmi3/` (FMI 3.0).
//!
//! The FMUs are the workspace members with a `<package>-model-description` binary. For each it
//! builds the cdylib in release, generates modelDescription.xml from the FMU's
//! variable table (the FMU crate's `<id>-model-description` binary, which uses the quick-xml
//! writers of the `fmi2` crate and, with `--fmi3`, of the `fmi3` crate), checks each against the
//! committed copy in `modelDescription/` and `modelDescription/fmi3/` (or updates those copies
//! with `--update-model-description`), and zips the .fmu files (deflate only). Both FMUs of a
//! model hold the same cdylib, which exports the fmi2* and the fmi3* functions.
//! It then writes the coupled system `saccade.ssp` (SSP 1.0: the saccade generator driving the
//! plant, see [`ssp`]) and the demo's input file, the seed's 10 deg pulse-step for fmpy's
//! `--input-file` (printed by the generator crate's `saccade-generator-input-csv`, so that the
//! pulse-step law has one copy, in the generator crate).
//!
//! The FMU crates are run as separate binaries rather than linked in, because each of them
//! exports the same fmi2* (and fmi3*) symbols and two of them cannot be linked into one
//! executable.

mod ssp;

use std::error::Error;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

type Result<T> = std::result::Result<T, Box<dyn Error>>;

/// One FMU of the workspace: a member crate with a `<package>-model-description` binary (which
/// every FMU crate has: it prints the FMI 2.0 description, [`fmi2::model_description_tool`], or
/// with `--fmi3` the FMI 3.0 one). The list is found, not written here: adding an FMU crate to
/// the workspace adds it to the build.
struct Fmu {
    /// Cargo package name.
    package: String,
    /// modelIdentifier (file name of the shared library inside the FMU), read from the
    /// generated modelDescription.xml.
    model_identifier: String,
    /// The binary that prints modelDescription.xml.
    description_binary: String,
}

/// The quoted strings of a TOML array or value written on one line, e.g. `members = ["a", "b"]`.
fn quoted(line: &str) -> Vec<String> {
    line.split('"')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

/// The FMU crates among the workspace members of `root/Cargo.toml`, in members order.
fn workspace_fmus(root: &Path) -> Result<Vec<(String, String)>> {
    let manifest = fs::read_to_string(root.join("Cargo.toml"))?;
    let members = manifest
        .lines()
        .find(|l| l.trim_start().starts_with("members"))
        .map(quoted)
        .ok_or("no `members = [...]` line in the workspace Cargo.toml")?;
    let mut fmus = Vec::new();
    for member in members {
        let text = fs::read_to_string(root.join(&member).join("Cargo.toml"))?;
        let package = text
            .lines()
            .skip_while(|l| l.trim() != "[package]")
            .find(|l| l.trim_start().starts_with("name"))
            .and_then(|l| quoted(l).into_iter().next())
            .ok_or_else(|| format!("{member}/Cargo.toml has no package name"))?;
        let binary = format!("{package}-model-description");
        if text.contains(&format!("name = \"{binary}\"")) {
            fmus.push((package, binary));
        }
    }
    Ok(fmus)
}

/// The FMUs that saccade.ssp couples (the workspace's other FMUs, e.g. the toy `decay` of the
/// layer's tests, are packaged but not part of the system).
const SSP_FMUS: [&str; 2] = ["eye", "saccade_generator"];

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

/// Builds, in release, the libraries and model-description binaries of `fmus` and the extra
/// binaries `tools` (package, binary), in one cargo invocation.
fn build(root: &Path, fmus: &[(String, String)], tools: &[(&str, &str)]) -> Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command.current_dir(root).args(["build", "--release"]);
    for (package, binary) in fmus {
        command.args(["-p", package, "--bin", binary]);
    }
    for (package, binary) in tools {
        command.args(["-p", package, "--bin", binary]);
    }
    command.arg("--lib");
    let status = command.status()?;
    if !status.success() {
        return Err("building the FMUs failed".into());
    }
    Ok(())
}

/// The `modelIdentifier` attribute of a generated modelDescription.xml.
fn model_identifier(description: &[u8]) -> Result<String> {
    let text = String::from_utf8_lossy(description);
    let key = "modelIdentifier=\"";
    let start = text
        .find(key)
        .ok_or("no modelIdentifier in modelDescription.xml")?
        + key.len();
    let end = text[start..]
        .find('"')
        .ok_or("unterminated modelIdentifier")?;
    Ok(text[start..start + end].to_owned())
}

/// What differs between the FMI 2.0 and the FMI 3.0 FMU of a model.
struct Version {
    /// Arguments of the model-description binary.
    args: &'static [&'static str],
    /// Directory of the committed descriptions, relative to the workspace root.
    committed_dir: &'static str,
    /// Directory of the .fmu files, relative to the target directory.
    fmu_dir: &'static str,
    /// Platform directory of the shared library inside the FMU.
    platform: &'static str,
}

const FMI2: Version = Version {
    args: &[],
    committed_dir: "modelDescription",
    fmu_dir: "fmu",
    platform: "linux64",
};

const FMI3: Version = Version {
    args: &["--fmi3"],
    committed_dir: "modelDescription/fmi3",
    fmu_dir: "fmu/fmi3",
    platform: "x86_64-linux",
};

fn model_description(
    root: &Path,
    target: &Path,
    fmu: &Fmu,
    version: &Version,
    update: bool,
) -> Result<Vec<u8>> {
    let generated =
        run(Command::new(target.join("release").join(&fmu.description_binary)).args(version.args))?;
    let committed_path = root
        .join(version.committed_dir)
        .join(format!("{}.xml", fmu.model_identifier));
    let committed = fs::read(&committed_path).unwrap_or_default();
    if committed != generated {
        if update {
            fs::create_dir_all(root.join(version.committed_dir))?;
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
         departs from the printed paper are described in the project's docs/: model.md, \
         variables.md, departures.md, fmi-support.md.</p>\n</body></html>\n",
        id = fmu.model_identifier,
        version = env!("CARGO_PKG_VERSION"),
    )
}

fn zip_fmu(target: &Path, fmu: &Fmu, version: &Version, description: &[u8]) -> Result<PathBuf> {
    let library = target
        .join("release")
        .join(format!("lib{}.so", fmu.package.replace('-', "_")));
    let binary = fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))?;
    let out_dir = target.join(version.fmu_dir);
    fs::create_dir_all(&out_dir)?;
    let path = out_dir.join(format!("{}.fmu", fmu.model_identifier));
    let mut zip = zip::ZipWriter::new(fs::File::create(&path)?);
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(description)?;
    zip.start_file(
        format!("binaries/{}/{}.so", version.platform, fmu.model_identifier),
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
    let found = workspace_fmus(&root)?;
    build(&root, &found, &[("saccade-generator", INPUT_CSV_BINARY)])?;
    let mut packaged = Vec::new();
    for (package, description_binary) in found {
        let description = run(&mut Command::new(
            target.join("release").join(&description_binary),
        ))?;
        let fmu = Fmu {
            model_identifier: model_identifier(&description)?,
            package,
            description_binary,
        };
        let description = model_description(&root, &target, &fmu, &FMI2, update)?;
        let path = zip_fmu(&target, &fmu, &FMI2, &description)?;
        println!("wrote {}", path.display());
        let description3 = model_description(&root, &target, &fmu, &FMI3, update)?;
        let path3 = zip_fmu(&target, &fmu, &FMI3, &description3)?;
        println!("wrote {}", path3.display());
        packaged.push((fmu.model_identifier, fs::read(&path)?));
    }
    let packaged: Vec<(&str, Vec<u8>)> = packaged
        .iter()
        .filter(|(id, _)| SSP_FMUS.contains(&id.as_str()))
        .map(|(id, bytes)| (id.as_str(), bytes.clone()))
        .collect();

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
