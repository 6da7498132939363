//! SmaFinger.fmu and SmaPid.fmu through an independent Rust importer, the `fmi` crate
//! (rust-fmi): unzip, parse modelDescription.xml, dlopen, instantiate CS, step, terminate.
//!
//! The .fmu files are written here, not taken from dist/: `cargo test` runs before anything
//! has built dist/ (and does not build cdylib-only crates such as sma-finger-fmi2 at all), so the
//! test builds the two cdylibs itself with `cargo build --release` into a target directory of
//! its own (`<target>/import-fmi`; the outer cargo holds the lock on `<target>` itself) and
//! packs them with packaging's `write_fmu_at`, the function `cargo run -p packaging` uses.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use model_description::Generation;
use packaging::cargo::Workspace;
use packaging::fmu::{FmiVersion, write_fmu_at};
use packaging::fmus::{Fmu, fmus};

/// Prints the FMUs' log messages (fmi-sys's logger shim forwards them to the `log` crate).
struct StderrLogger;

impl log::Log for StderrLogger {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Info
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!(
                "[{}] {}: {}",
                record.level(),
                record.target(),
                record.args()
            );
        }
    }
    fn flush(&self) {}
}

static LOGGER: StderrLogger = StderrLogger;

/// Builds both cdylibs once (the tests of this file share it) and writes the two .fmu files;
/// returns the directory holding them.
fn fmu_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let _ = log::set_logger(&LOGGER).map(|()| log::set_max_level(log::LevelFilter::Info));
        let workspace = Workspace::locate().unwrap_or_else(|e| panic!("{e}"));
        let target = workspace.target_dir.join("import-fmi");
        let table: Vec<Fmu> = fmus()
            .into_iter()
            .filter(|f| matches!(f.package, "sma-finger-fmi2" | "sma-pid-fmi2"))
            .collect();
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let mut build = Command::new(cargo);
        build
            .args(["build", "--release", "--locked", "--manifest-path"])
            .arg(workspace.root.join("Cargo.toml"))
            .arg("--target-dir")
            .arg(&target);
        for f in &table {
            build.args(["-p", f.package]);
        }
        let status = build.status().expect("running cargo build");
        assert!(
            status.success(),
            "cargo build of the FMU cdylibs failed: {status}"
        );

        let dir = target.join("fmus");
        std::fs::create_dir_all(&dir).expect("create fmu dir");
        let generation = Generation::at(1_700_000_000).expect("representable");
        for f in &table {
            let so = target
                .join("release")
                .join(format!("lib{}.so", f.package.replace('-', "_")));
            let out = dir.join(format!("{}.fmu", f.decl.model_identifier));
            write_fmu_at(
                FmiVersion::Fmi2,
                f.decl,
                &f.guid,
                &so,
                f.assumptions,
                &out,
                &generation,
            )
            .unwrap_or_else(|e| panic!("packing {}: {e}", so.display()));
        }
        dir
    })
}

fn import(id: &str) -> Fmi2Import {
    let path = fmu_dir().join(format!("{id}.fmu"));
    fmi::import::from_path(&path).unwrap_or_else(|e| panic!("importing {}: {e}", path.display()))
}

fn real(inst: &mut impl Common, vr: u32) -> f64 {
    let mut v = [f64::NAN];
    inst.get_real(&[vr], &mut v).expect("fmi2GetReal");
    v[0]
}

// SmaFinger value references (sma_models::finger)
const T_WIRE: u32 = 0;
const PHI: u32 = 10;
const XI: u32 = 11;
const DELAY: u32 = 121;
const PHI0: u32 = 122;

#[test]
fn finger_heated_to_91_5_degc_moves_from_20_to_5_deg_after_the_delay() {
    let fmu = import("SmaFinger");
    let mut inst = fmu
        .instantiate_cs("finger", false, true)
        .expect("fmi2Instantiate");
    assert_eq!(inst.get_version(), "2.0");
    assert_eq!(inst.get_types_platform(), "default");

    inst.set_real(&[PHI0, DELAY], &[20.0, 0.4])
        .expect("start values");
    inst.set_real(&[T_WIRE], &[91.5]).expect("T_wire");
    inst.setup_experiment(None, 0.0, Some(3.0)).expect("setup");
    inst.enter_initialization_mode().expect("enter init");
    inst.exit_initialization_mode().expect("exit init");
    // phi0 = 20 deg holds at T_phi0 = 33 degC; the wire starts at T_wire0 = 23 degC, a little
    // shorter by thermal contraction
    let phi_start = real(&mut inst, PHI);
    assert!((phi_start - 20.0).abs() < 0.25, "phi(0) = {phi_start}");

    let h = 0.01;
    let mut t = 0.0;
    let mut trace = Vec::new();
    for k in 0..300 {
        inst.do_step(t, h, true).expect("fmi2DoStep");
        t = f64::from(k + 1) * h;
        trace.push((t, real(&mut inst, PHI)));
    }
    assert!((inst.last_successful_time().expect("status") - 3.0).abs() < 1e-9);

    // the wire still sees its 23 degC past until the 0.4 s transport delay has elapsed
    for &(t, phi) in trace.iter().filter(|(t, _)| *t <= 0.4 - 1e-9) {
        assert!(
            (phi - phi_start).abs() < 1e-9,
            "phi({t:.2}) = {phi} before the delay"
        );
    }
    let moved = trace
        .iter()
        .find(|(_, phi)| *phi < 19.0)
        .expect("phi never moved");
    assert!(moved.0 > 0.4, "phi left 20 deg at t = {}", moved.0);
    let phi_end = trace.last().expect("steps").1;
    assert!(
        (phi_end - 5.0).abs() < 0.5,
        "phi(3 s) = {phi_end}, expected ~5 deg"
    );
    let xi = real(&mut inst, XI);
    assert!(xi < 0.05, "above A_f the wire is austenite, xi = {xi}");

    inst.terminate().expect("fmi2Terminate");
}

// SmaPid value references (sma_models::pid)
const PHI_REF: u32 = 0;
const PID_PHI: u32 = 1;
const T_CMD: u32 = 10;
const T_FF: u32 = 11;
const T_MIN: u32 = 103;
const T_MAX: u32 = 104;
const STRATEGY: u32 = 210;

#[test]
fn pid_commands_more_heat_when_the_finger_hangs_low() {
    let fmu = import("SmaPid");
    let mut inst = fmu
        .instantiate_cs("pid", false, true)
        .expect("fmi2Instantiate");
    inst.set_real(&[PHI_REF, PID_PHI], &[10.0, 10.0])
        .expect("start values");
    // the paper's PID (the sign convention of its gains); the default is the tracking strategy
    inst.set_integer(&[STRATEGY], &[0]).expect("strategy");
    inst.enter_initialization_mode().expect("enter init");
    inst.exit_initialization_mode().expect("exit init");
    let mut t = 0.0;
    for _ in 0..10 {
        inst.do_step(t, 0.01, true).expect("fmi2DoStep");
        t += 0.01;
    }
    let (t_min, t_max) = (real(&mut inst, T_MIN), real(&mut inst, T_MAX));
    let on_target = real(&mut inst, T_CMD);
    let t_ff = real(&mut inst, T_FF);
    assert!(t_ff > t_min && t_ff < t_max, "T_ff = {t_ff}");
    assert!(
        (on_target - t_ff).abs() < 1.0,
        "T_cmd {on_target} vs T_ff {t_ff}"
    );

    // e = phi - phi_ref > 0: too low, so heat more
    inst.set_real(&[PID_PHI], &[15.0]).expect("phi");
    for _ in 0..10 {
        inst.do_step(t, 0.01, true).expect("fmi2DoStep");
        t += 0.01;
    }
    let low = real(&mut inst, T_CMD);
    assert!(
        low > on_target && low <= t_max,
        "T_cmd {low} vs {on_target}"
    );
    inst.terminate().expect("fmi2Terminate");
}
