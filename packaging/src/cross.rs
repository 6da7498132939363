//! Building the FMU cdylibs for a platform other than the host: Debian's cargo and rustc
//! (`rustc-web`), the standard library compiled from `rust-web-src` (`-Zbuild-std`), and the
//! platform's GCC as linker.
//!
//! All cross platforms share one target directory, `<target>/cross`: cargo keeps each
//! target's artifacts, its compiled std included, under `<target>/cross/<triple>/`, so std is
//! compiled once per target and reused by every later run, and the host-side build scripts
//! are compiled once for both.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::cargo::Workspace;
use crate::error::Error;
use crate::platform::{CROSS_CARGO, CROSS_RUSTC, Platform};

/// `<target>/cross`, the target directory of every cross build.
pub fn cross_target_dir(workspace: &Workspace) -> PathBuf {
    workspace.target_dir.join("cross")
}

/// The cargo profile of the cross builds (Cargo.toml: release with 16 codegen units, thin LTO kept).
pub const PROFILE: &str = "cross";

/// The command that builds `packages` for every platform of `platforms` in one cargo
/// invocation, so that the two targets' std and libraries compile side by side.
pub fn build_command(workspace: &Workspace, platforms: &[Platform], packages: &[&str]) -> Command {
    let mut command = Command::new(CROSS_CARGO);
    command
        .args(["build", "--profile", PROFILE])
        // panic_unwind: the profile keeps unwinding (the FMI layer catches panics); std's
        // features without `backtrace`, whose symbolizer (gimli, object, addr2line) no FMU
        // uses: the layer logs a panic's message, never a backtrace.
        .arg("-Zbuild-std=std,panic_unwind")
        .arg("-Zbuild-std-features=panic-unwind")
        .arg("--target-dir")
        .arg(cross_target_dir(workspace))
        .arg("--manifest-path")
        .arg(workspace.root.join("Cargo.toml"));
    for platform in platforms {
        command
            .args(["--target", platform.rust_target()])
            .env(platform.linker_variable(), platform.cross_linker());
        if let Some((variable, flags)) = platform.reproducible_rustflags() {
            command.env(variable, flags);
        }
    }
    for package in packages {
        command.args(["-p", package]);
    }
    command
        // -Zbuild-std is unstable; Debian's compiler is a stable one.
        .env("RUSTC_BOOTSTRAP", "1")
        .env("RUSTC", CROSS_RUSTC)
        // `cargo run` exported the rustup toolchain's variables; the nested build must not
        // pick up that toolchain or its wrappers.
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("RUSTC_WRAPPER")
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_BUILD_TARGET");
    command
}

/// Builds `packages` for `platforms`; output is shown to the user.
pub fn build(
    workspace: &Workspace,
    platforms: &[Platform],
    packages: &[&str],
) -> Result<(), Error> {
    let names: Vec<&str> = platforms.iter().map(|p| p.rust_target()).collect();
    let what = format!("cross build for {}", names.join(" and "));
    let status = build_command(workspace, platforms, packages)
        .status()
        .map_err(Error::io(format!("running {CROSS_CARGO} for the {what}")))?;
    if status.success() {
        Ok(())
    } else {
        Err(Error::Cargo(format!("{what} failed ({status})")))
    }
}

/// The library cargo wrote for `package`'s cdylib `crate_name` on `platform`.
pub fn library(workspace: &Workspace, platform: Platform, crate_name: &str) -> PathBuf {
    library_in(&cross_target_dir(workspace), platform, crate_name)
}

fn library_in(cross_dir: &Path, platform: Platform, crate_name: &str) -> PathBuf {
    cross_dir
        .join(platform.rust_target())
        .join(PROFILE)
        .join(platform.cargo_library_name(crate_name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn libraries_land_under_the_triple() {
        let p = library_in(Path::new("/t/cross"), Platform::WindowsX86_64, "sma_finger");
        assert_eq!(
            p,
            Path::new("/t/cross/x86_64-pc-windows-gnu/cross/sma_finger.dll")
        );
    }
}
