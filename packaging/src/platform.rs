//! The platforms an FMU carries binaries for: each one's Rust target, its FMI 2.0 and FMI 3.0
//! binary folders, the library file name, and the Debian packages its cross toolchain comes
//! from. `--platforms` of the main job selects among them (see [`Selection`]).

use std::fmt;
use std::path::Path;

/// A platform the main job can build an FMU binary for on this Linux machine. macOS is not
/// among them: it needs Apple's SDK and linker, which no Debian package provides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Platform {
    LinuxX86_64,
    LinuxAarch64,
    WindowsX86_64,
}

/// Debian's second Rust (`rustc-web`, `cargo-web`) and the standard library's sources
/// (`rust-web-src`): the rustup toolchain has no std for other targets and cannot fetch one,
/// so the cross builds compile std themselves (`-Zbuild-std`) with these.
pub const CROSS_CARGO: &str = "/usr/bin/cargo";
pub const CROSS_RUSTC: &str = "/usr/bin/rustc";
/// Where `-Zbuild-std` looks for std's sources: `$(rustc --print sysroot)/lib/rustlib/src/rust/library`.
pub const CROSS_STD_SOURCES: &str = "/usr/lib/rustlib/src/rust/library/Cargo.lock";
const CROSS_RUST_PACKAGES: [&str; 3] = ["rustc-web", "cargo-web", "rust-web-src"];

impl Platform {
    pub const ALL: [Platform; 3] = [
        Platform::LinuxX86_64,
        Platform::LinuxAarch64,
        Platform::WindowsX86_64,
    ];

    /// The platform packaging itself was compiled for, if it is one of ours.
    pub fn host() -> Option<Platform> {
        if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
            Some(Platform::LinuxX86_64)
        } else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
            Some(Platform::LinuxAarch64)
        } else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
            Some(Platform::WindowsX86_64)
        } else {
            None
        }
    }

    /// The FMI 3.0 platform tuple (FMI 3.0.1 §2.5.1.4.1), also the name `--platforms` takes.
    pub fn name(self) -> &'static str {
        self.fmi3_folder()
    }

    pub fn from_name(name: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The Rust target the binary is compiled for. Windows: the `-gnu` target, linked by
    /// mingw-w64, so that no MSVC runtime is needed; its DLLs import only system DLLs.
    pub fn rust_target(self) -> &'static str {
        match self {
            Platform::LinuxX86_64 => "x86_64-unknown-linux-gnu",
            Platform::LinuxAarch64 => "aarch64-unknown-linux-gnu",
            Platform::WindowsX86_64 => "x86_64-pc-windows-gnu",
        }
    }

    /// `binaries/<folder>/` of an FMI 3.0 FMU.
    pub fn fmi3_folder(self) -> &'static str {
        match self {
            Platform::LinuxX86_64 => "x86_64-linux",
            Platform::LinuxAarch64 => "aarch64-linux",
            Platform::WindowsX86_64 => "x86_64-windows",
        }
    }

    /// `binaries/<folder>/` of an FMI 2.0 FMU. FMI 2.0.4 §2.3 standardises win64 and linux64
    /// ("64" meaning 64-bit x86) and says that "for any other platforms the platform tuples
    /// defined in the FMI 3.0 Specification ... should be used": hence aarch64-linux
    /// (docs/architecture.md, "Platforms", says what importers make of it).
    pub fn fmi2_folder(self) -> &'static str {
        match self {
            Platform::LinuxX86_64 => "linux64",
            Platform::LinuxAarch64 => "aarch64-linux",
            Platform::WindowsX86_64 => "win64",
        }
    }

    /// The shared library's extension in the FMU: `<modelIdentifier>.<extension>`.
    pub fn extension(self) -> &'static str {
        match self {
            Platform::WindowsX86_64 => "dll",
            _ => "so",
        }
    }

    /// The file name cargo gives the cdylib of crate `crate_name` on this platform.
    pub fn cargo_library_name(self, crate_name: &str) -> String {
        let stem = crate_name.replace('-', "_");
        match self {
            Platform::WindowsX86_64 => format!("{stem}.dll"),
            _ => format!("lib{stem}.so"),
        }
    }

    /// The C compiler that links this platform's binaries when it is not the host.
    pub fn cross_linker(self) -> &'static str {
        match self {
            Platform::LinuxX86_64 => "x86_64-linux-gnu-gcc",
            Platform::LinuxAarch64 => "aarch64-linux-gnu-gcc",
            Platform::WindowsX86_64 => "x86_64-w64-mingw32-gcc",
        }
    }

    /// The Debian packages that provide the cross linker and C runtime.
    fn linker_packages(self) -> &'static [&'static str] {
        match self {
            Platform::LinuxX86_64 => &["gcc-x86-64-linux-gnu", "libc6-dev-amd64-cross"],
            Platform::LinuxAarch64 => &["gcc-aarch64-linux-gnu", "libc6-dev-arm64-cross"],
            Platform::WindowsX86_64 => &["gcc-mingw-w64-x86-64"],
        }
    }

    /// Every Debian package a cross build for this platform needs.
    pub fn cross_packages(self) -> Vec<&'static str> {
        let mut packages = CROSS_RUST_PACKAGES.to_vec();
        packages.extend_from_slice(self.linker_packages());
        packages
    }

    /// The target's rustflags variable and the flags that make its binaries depend on the
    /// sources alone: GNU ld writes the link time into a PE file's headers unless told not
    /// to, and two builds of one commit would then differ in the Windows DLLs (and so in the
    /// `.fmu`, whose other members are already reproducible with `SOURCE_DATE_EPOCH`).
    /// ELF has no such field.
    pub fn reproducible_rustflags(self) -> Option<(String, &'static str)> {
        match self {
            Platform::WindowsX86_64 => Some((
                self.cargo_target_variable("RUSTFLAGS"),
                "-C link-arg=-Wl,--no-insert-timestamp",
            )),
            _ => None,
        }
    }

    /// `CARGO_TARGET_<TRIPLE>_LINKER`, the variable that names the linker to cargo.
    pub fn linker_variable(self) -> String {
        self.cargo_target_variable("LINKER")
    }

    /// `CARGO_TARGET_<TRIPLE>_<key>`: cargo's per-target configuration in the environment.
    fn cargo_target_variable(self, key: &str) -> String {
        format!(
            "CARGO_TARGET_{}_{key}",
            self.rust_target().to_uppercase().replace('-', "_")
        )
    }
}

impl fmt::Display for Platform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a cross build for a platform lacks on this machine: the files and programs looked
/// for, each with the package that brings it.
pub fn missing_toolchain(platform: Platform, path: Option<&std::ffi::OsStr>) -> Vec<&'static str> {
    let mut missing = Vec::new();
    for (file, package) in [
        (CROSS_CARGO, "cargo-web"),
        (CROSS_RUSTC, "rustc-web"),
        (CROSS_STD_SOURCES, "rust-web-src"),
    ] {
        if !Path::new(file).is_file() {
            missing.push(package);
        }
    }
    if !on_path(platform.cross_linker(), path) {
        missing.extend_from_slice(platform.linker_packages());
    }
    missing
}

/// Whether `program` is an executable file in one of the directories of `path` (`$PATH`).
fn on_path(program: &str, path: Option<&std::ffi::OsStr>) -> bool {
    path.is_some_and(|p| {
        std::env::split_paths(p).any(|dir| {
            let candidate = dir.join(program);
            candidate.is_file() && is_executable(&candidate)
        })
    })
}

#[cfg(unix)]
fn is_executable(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt as _;
    std::fs::metadata(path).is_ok_and(|m| m.permissions().mode() & 0o111 != 0)
}

#[cfg(not(unix))]
fn is_executable(_path: &Path) -> bool {
    true
}

/// The `--platforms` option: which platforms the main job builds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Selection {
    /// No option: the host and every platform whose toolchain is installed; the others are
    /// skipped with one line saying how to install them.
    Available,
    /// `host`: the host platform only.
    Host,
    /// `all`, or a comma-separated list of platform names: exactly these, and a missing
    /// toolchain is an error.
    These(Vec<Platform>),
}

/// `--platforms VALUE` or `--platforms=VALUE` in `args` (the arguments after the program
/// name); `list` is answered by the caller, so it parses to `None` here with a flag.
#[derive(Debug, PartialEq, Eq)]
pub enum PlatformsArg {
    Select(Selection),
    /// `--platforms list`: print the platforms and their state, build nothing.
    List,
}

/// Reads `--platforms` from the command line; an unknown value is an error naming the valid
/// ones.
pub fn parse_platforms_arg(args: &[String]) -> Result<PlatformsArg, String> {
    let mut value = None;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        if arg == "--platforms" {
            value = Some(
                it.next()
                    .ok_or("--platforms needs a value: host, all, list or names")?
                    .clone(),
            );
        } else if let Some(v) = arg.strip_prefix("--platforms=") {
            value = Some(v.to_string());
        }
    }
    let Some(value) = value else {
        return Ok(PlatformsArg::Select(Selection::Available));
    };
    match value.as_str() {
        "list" => Ok(PlatformsArg::List),
        "host" => Ok(PlatformsArg::Select(Selection::Host)),
        "all" => Ok(PlatformsArg::Select(Selection::These(
            Platform::ALL.to_vec(),
        ))),
        names => {
            let mut platforms = Vec::new();
            for name in names.split(',').map(str::trim).filter(|n| !n.is_empty()) {
                let p = Platform::from_name(name).ok_or_else(|| {
                    format!(
                        "unknown platform {name:?} in --platforms: use host, all, list or \
                         a comma-separated list of {}",
                        names_of(&Platform::ALL)
                    )
                })?;
                if !platforms.contains(&p) {
                    platforms.push(p);
                }
            }
            if platforms.is_empty() {
                return Err("--platforms got an empty list".into());
            }
            platforms.sort();
            Ok(PlatformsArg::Select(Selection::These(platforms)))
        }
    }
}

pub fn names_of(platforms: &[Platform]) -> String {
    platforms
        .iter()
        .map(|p| p.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// What the main job will build, and what it skipped for want of a toolchain.
#[derive(Debug, PartialEq, Eq)]
pub struct Plan {
    /// host first, then the cross platforms, in [`Platform::ALL`] order
    pub build: Vec<Platform>,
    pub skipped: Vec<Platform>,
    /// the Debian packages the skipped platforms need, once each, in a stable order
    pub install: Vec<&'static str>,
}

impl Plan {
    /// `missing(p)` lists the packages platform `p`'s cross toolchain lacks (empty: ready).
    pub fn new(
        selection: &Selection,
        host: Platform,
        missing: impl Fn(Platform) -> Vec<&'static str>,
    ) -> Result<Plan, String> {
        let wanted: Vec<Platform> = match selection {
            Selection::Host => vec![host],
            Selection::Available => Platform::ALL.to_vec(),
            Selection::These(list) => list.clone(),
        };
        let mut build = vec![host];
        let mut skipped = Vec::new();
        let mut install: Vec<&'static str> = Vec::new();
        for p in wanted.into_iter().filter(|&p| p != host) {
            let lacks = missing(p);
            if lacks.is_empty() {
                build.push(p);
                continue;
            }
            if let Selection::These(_) = selection {
                return Err(format!(
                    "cannot build {p}: its cross toolchain is missing; install with: \
                     {}",
                    install_command(&lacks)
                ));
            }
            skipped.push(p);
            for package in lacks {
                if !install.contains(&package) {
                    install.push(package);
                }
            }
        }
        Ok(Plan {
            build,
            skipped,
            install,
        })
    }

    /// The one line the main job prints about skipped platforms, if it skipped any.
    pub fn skipped_line(&self) -> Option<String> {
        if self.skipped.is_empty() {
            return None;
        }
        Some(format!(
            "skipped platforms {} (no cross toolchain); install with: {}",
            names_of(&self.skipped),
            install_command(&self.install)
        ))
    }
}

pub fn install_command(packages: &[&str]) -> String {
    format!(
        "sudo apt-get install --no-install-recommends {}",
        packages.join(" ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn folders_follow_fmi2_and_fmi3() {
        let rows: Vec<_> = Platform::ALL
            .iter()
            .map(|p| (p.fmi2_folder(), p.fmi3_folder(), p.extension()))
            .collect();
        assert_eq!(
            rows,
            [
                ("linux64", "x86_64-linux", "so"),
                ("aarch64-linux", "aarch64-linux", "so"),
                ("win64", "x86_64-windows", "dll"),
            ]
        );
        assert_eq!(Platform::host(), Some(Platform::LinuxX86_64));
    }

    #[test]
    fn cargo_names_libraries_per_target() {
        assert_eq!(
            Platform::WindowsX86_64.cargo_library_name("sma-finger"),
            "sma_finger.dll"
        );
        assert_eq!(
            Platform::LinuxAarch64.cargo_library_name("sma-finger"),
            "libsma_finger.so"
        );
        assert_eq!(
            Platform::WindowsX86_64.linker_variable(),
            "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER"
        );
    }

    #[test]
    fn parses_the_option() {
        assert_eq!(
            parse_platforms_arg(&args(&["--no-demo"])),
            Ok(PlatformsArg::Select(Selection::Available))
        );
        assert_eq!(
            parse_platforms_arg(&args(&["--platforms", "host"])),
            Ok(PlatformsArg::Select(Selection::Host))
        );
        assert_eq!(
            parse_platforms_arg(&args(&["--platforms=list"])),
            Ok(PlatformsArg::List)
        );
        assert_eq!(
            parse_platforms_arg(&args(&["--platforms", "x86_64-windows,x86_64-linux"])),
            Ok(PlatformsArg::Select(Selection::These(vec![
                Platform::LinuxX86_64,
                Platform::WindowsX86_64
            ])))
        );
        let err = parse_platforms_arg(&args(&["--platforms", "win64"])).unwrap_err();
        assert!(
            err.contains("\"win64\"") && err.contains("x86_64-windows"),
            "{err}"
        );
        assert!(parse_platforms_arg(&args(&["--platforms"])).is_err());
        assert!(parse_platforms_arg(&args(&["--platforms", ","])).is_err());
    }

    #[test]
    fn a_missing_toolchain_is_skipped_in_one_line() {
        let missing = |p: Platform| match p {
            Platform::WindowsX86_64 => vec!["gcc-mingw-w64-x86-64"],
            Platform::LinuxAarch64 => vec!["rustc-web", "gcc-aarch64-linux-gnu"],
            Platform::LinuxX86_64 => vec![],
        };
        let plan = Plan::new(&Selection::Available, Platform::LinuxX86_64, missing).unwrap();
        assert_eq!(plan.build, [Platform::LinuxX86_64]);
        assert_eq!(
            plan.skipped_line().as_deref(),
            Some(
                "skipped platforms aarch64-linux, x86_64-windows (no cross toolchain); install \
                 with: sudo apt-get install --no-install-recommends rustc-web \
                 gcc-aarch64-linux-gnu gcc-mingw-w64-x86-64"
            )
        );
        let err = Plan::new(
            &Selection::These(Platform::ALL.to_vec()),
            Platform::LinuxX86_64,
            missing,
        )
        .unwrap_err();
        assert!(err.starts_with("cannot build aarch64-linux"), "{err}");
    }

    #[test]
    fn the_host_is_always_built_first() {
        let ready = |_| vec![];
        let plan = Plan::new(&Selection::Available, Platform::LinuxX86_64, ready).unwrap();
        assert_eq!(plan.build, Platform::ALL);
        assert_eq!(plan.skipped_line(), None);
        let plan = Plan::new(&Selection::Host, Platform::LinuxX86_64, ready).unwrap();
        assert_eq!(plan.build, [Platform::LinuxX86_64]);
        let only_windows = Selection::These(vec![Platform::WindowsX86_64]);
        let plan = Plan::new(&only_windows, Platform::LinuxX86_64, ready).unwrap();
        assert_eq!(plan.build, [Platform::LinuxX86_64, Platform::WindowsX86_64]);
    }

    #[test]
    fn finds_programs_on_a_path() {
        let path = std::env::var_os("PATH");
        assert!(on_path("sh", path.as_deref()));
        assert!(!on_path("no-such-program-here", path.as_deref()));
        assert!(!on_path("sh", None));
    }
}
