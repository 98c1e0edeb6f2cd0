//! How fmu-build compiles and links the FMUs' libraries: with cargo-zigbuild for
//! `x86_64-unknown-linux-gnu.2.17`, so that every packaged binary needs glibc 2.17 at most
//! (manylinux2014: RHEL/CentOS 7 and every x86_64 Linux since), or, with `--host-link`, with
//! plain cargo against the build machine's glibc (a binary that loads only on a glibc as new).
//!
//! cargo-zigbuild compiles with rustc as usual and links with `zig cc` against zig's glibc 2.17
//! stubs: the code is the same, the symbols it binds are older versions (`pow@GLIBC_2.2.5`
//! instead of `pow@GLIBC_2.29`, `pthread_key_create@GLIBC_2.2.5` in libpthread instead of
//! `@GLIBC_2.34` in libc). Both come from PyPI (`cargo-zigbuild`, `ziglang`), which
//! scripts/setup-venv.sh installs into the repository's `.venv`.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::Result;

/// The Rust target of the FMUs' Linux binaries.
pub const LINUX_TARGET: &str = "x86_64-unknown-linux-gnu";

/// cargo-zigbuild's name for [`LINUX_TARGET`] linked against glibc 2.17 (cargo itself sees
/// [`LINUX_TARGET`]: the output goes to `target/x86_64-unknown-linux-gnu/release`).
pub const GLIBC_2_17_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";

/// The environment variable that names a cargo-zigbuild executable to use.
pub const CARGO_ZIGBUILD_VAR: &str = "CARGO_ZIGBUILD";

/// The linker of the FMUs' libraries (and of the binaries built with them).
#[derive(Debug)]
pub enum Linker {
    /// cargo-zigbuild at this path, linking against glibc 2.17.
    Zig(PathBuf),
    /// Plain cargo: linked against the build machine's glibc.
    Host,
}

/// An executable called `name` in one of the directories of `path` (a PATH value).
fn on_path(name: &str, path: Option<OsString>) -> Option<PathBuf> {
    std::env::split_paths(&path?)
        .map(|dir| dir.join(name))
        .find(|candidate| candidate.is_file())
}

/// Where cargo-zigbuild is: `$CARGO_ZIGBUILD`, else the repository venv's
/// `.venv/bin/cargo-zigbuild` (scripts/setup-venv.sh), else the PATH's.
pub fn find_cargo_zigbuild(root: &Path) -> Option<PathBuf> {
    if let Some(explicit) = std::env::var_os(CARGO_ZIGBUILD_VAR) {
        let explicit = PathBuf::from(explicit);
        return explicit.is_file().then_some(explicit);
    }
    let venv = root.join(".venv").join("bin").join("cargo-zigbuild");
    if venv.is_file() {
        return Some(venv);
    }
    on_path("cargo-zigbuild", std::env::var_os("PATH"))
}

/// The message when cargo-zigbuild is missing.
pub fn missing_message(root: &Path) -> String {
    format!(
        "cargo-zigbuild not found (neither ${CARGO_ZIGBUILD_VAR}, {} nor on the PATH).\n\
         fmu-build links the FMUs' libraries with cargo-zigbuild and zig against glibc 2.17, so \
         that they load on any x86_64 Linux since glibc 2.17 (manylinux2014). Install both from \
         PyPI:\n    scripts/setup-venv.sh      (puts cargo-zigbuild and ziglang into .venv)\n\
         or  pip install cargo-zigbuild ziglang   (then have cargo-zigbuild on the PATH)\n\
         or build FMUs that load only on a glibc as new as this machine's:\n    \
         cargo run --release -p fmu-build -- --host-link",
        root.join(".venv/bin/cargo-zigbuild").display()
    )
}

impl Linker {
    /// The linker to use: cargo-zigbuild, or the host's with `host_link`; an error saying how to
    /// get cargo-zigbuild when it is missing.
    pub fn choose(root: &Path, host_link: bool) -> Result<Linker> {
        if host_link {
            return Ok(Linker::Host);
        }
        find_cargo_zigbuild(root)
            .map(Linker::Zig)
            .ok_or_else(|| missing_message(root).into())
    }

    /// The directory that the release build writes its libraries and binaries into.
    pub fn output_dir(&self, target: &Path) -> PathBuf {
        match self {
            Linker::Zig(_) => target.join(LINUX_TARGET).join("release"),
            Linker::Host => target.join("release"),
        }
    }

    /// `cargo build --release` or its cargo-zigbuild equivalent, to be given the packages and
    /// targets.
    pub fn release_build(&self) -> Command {
        match self {
            Linker::Zig(cargo_zigbuild) => {
                let mut command = Command::new(cargo_zigbuild);
                // cargo-zigbuild runs zig as `zig` or `python3 -m ziglang`: put its own
                // directory (the venv's bin with the ziglang package's python3) first on PATH
                if let Some(dir) = cargo_zigbuild.parent() {
                    let path = std::env::var_os("PATH").unwrap_or_default();
                    let paths = std::iter::once(dir.to_path_buf())
                        .chain(std::env::split_paths(&path))
                        .collect::<Vec<_>>();
                    if let Ok(joined) = std::env::join_paths(paths) {
                        command.env("PATH", joined);
                    }
                }
                command.args(["zigbuild", "--release", "--target", GLIBC_2_17_TARGET]);
                command
            }
            Linker::Host => {
                let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
                let mut command = Command::new(cargo);
                command.args(["build", "--release"]);
                command
            }
        }
    }

    /// What the build log says about the linker.
    pub fn describe(&self) -> String {
        match self {
            Linker::Zig(path) => format!(
                "linking against glibc 2.17 with {} (--target {GLIBC_2_17_TARGET})",
                path.display()
            ),
            Linker::Host => "WARNING: --host-link: the FMUs' libraries are linked against this \
                             machine's glibc and load only on a glibc as new (not manylinux2014; \
                             tests/python/test_portability.py fails on them)"
                .to_owned(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_dirs() {
        let target = Path::new("/t");
        assert_eq!(
            Linker::Zig("cargo-zigbuild".into()).output_dir(target),
            Path::new("/t/x86_64-unknown-linux-gnu/release")
        );
        assert_eq!(Linker::Host.output_dir(target), Path::new("/t/release"));
    }

    #[test]
    fn zigbuild_command_targets_glibc_2_17() {
        let command = Linker::Zig("/venv/bin/cargo-zigbuild".into()).release_build();
        assert_eq!(command.get_program(), "/venv/bin/cargo-zigbuild");
        let args: Vec<_> = command.get_args().collect();
        assert_eq!(
            args,
            [
                "zigbuild",
                "--release",
                "--target",
                "x86_64-unknown-linux-gnu.2.17"
            ]
        );
        let path = command
            .get_envs()
            .find(|(k, _)| *k == "PATH")
            .and_then(|(_, v)| v)
            .expect("PATH set");
        assert_eq!(
            std::env::split_paths(path).next(),
            Some(PathBuf::from("/venv/bin"))
        );
    }

    #[test]
    fn missing_message_says_how_to_get_it() {
        let message = missing_message(Path::new("/repo"));
        assert!(message.contains("scripts/setup-venv.sh"), "{message}");
        assert!(
            message.contains("pip install cargo-zigbuild ziglang"),
            "{message}"
        );
        assert!(message.contains("--host-link"), "{message}");
    }

    #[test]
    fn finds_an_executable_on_a_path() {
        let dir = std::env::temp_dir().join(format!("fmu-build-path-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("cargo-zigbuild"), b"").unwrap();
        let path = std::env::join_paths([Path::new("/nonexistent"), &dir]).unwrap();
        assert_eq!(
            on_path("cargo-zigbuild", Some(path)),
            Some(dir.join("cargo-zigbuild"))
        );
        assert_eq!(on_path("cargo-zigbuild", None), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
