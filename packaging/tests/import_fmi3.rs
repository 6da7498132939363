//! The FMI 3.0 twins of SmaFinger and SmaPid through an independent Rust importer, the `fmi`
//! crate (rust-fmi, feature fmi3): unzip, parse the FMI 3.0 modelDescription.xml, dlopen
//! binaries/x86_64-linux/, instantiate CS, step with fmi3DoStep's out-arguments, terminate;
//! and the same numbers as the FMI 2.0 FMUs through the same importer, bit for bit.
//!
//! fmi-schema 0.8.0 (the `fmi` crate's XML reader) rejects two schema-valid parts of our
//! FMI 3.0 XML: it spells `<BaseUnit>`'s exponents `A` and `K` in lower case ("UnknownField
//! { name: BaseUnit, field: K }"), and its `<Float64>` has no `unit` attribute ("UnknownField
//! { name: FmiFloat64, field: unit }"), both under `strict(unknown_attribute)`. The importer
//! therefore gets a copy of the archive adapted to it ([`for_fmi_schema_0_8`]); the packed
//! FMU itself stays as written (fmpy validates it in tests/test_fmi3.py).
//!
//! Like import_fmi.rs, the test builds the cdylibs itself (FMI 2.0 and FMI 3.0) into
//! `<target>/import-fmi` (test binaries run one after the other, so the two files share that
//! directory and its compiled dependencies) and packs them with
//! `write_fmu_at` for both versions, the function `cargo run -p packaging` uses.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use model_description::Generation;
use packaging::cargo::Workspace;
use packaging::fmu::{FmiVersion, write_fmu_at};
use packaging::fmus::{Fmu, fmus};

/// Builds the four cdylibs once and writes dist-like `fmi2/` and `fmi3/` directories.
fn fmu_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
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
            build.args(["-p", f.package, "-p", f.package_fmi3]);
        }
        let status = build.status().expect("running cargo build");
        assert!(
            status.success(),
            "cargo build of the cdylibs failed: {status}"
        );

        let dir = target.join("fmus3");
        let generation = Generation::at(1_700_000_000).expect("representable");
        for sub in ["fmi2", "fmi3"] {
            std::fs::create_dir_all(dir.join(sub)).expect("create fmu dir");
        }
        for f in &table {
            let lib = |package: &str| {
                target
                    .join("release")
                    .join(format!("lib{}.so", package.replace('-', "_")))
            };
            let id = f.decl.model_identifier;
            write_fmu_at(
                FmiVersion::Fmi2,
                f.decl,
                &f.guid,
                &lib(f.package),
                "",
                &dir.join(format!("fmi2/{id}.fmu")),
                &generation,
            )
            .unwrap_or_else(|e| panic!("packing {id}: {e}"));
            let fmu3 = dir.join(format!("fmi3/{id}.fmu"));
            write_fmu_at(
                FmiVersion::Fmi3,
                f.decl,
                &f.token,
                &lib(f.package_fmi3),
                "",
                &fmu3,
                &generation,
            )
            .unwrap_or_else(|e| panic!("packing {id} (FMI 3.0): {e}"));
            for_fmi_schema_0_8(&fmu3);
        }
        dir
    })
}

/// Rewrites the archive's modelDescription.xml for fmi-schema 0.8.0 (see the module comment):
/// `<BaseUnit A=".." K="..">` as `a`/`k` (only `<BaseUnit>` has attributes so named), and
/// the variables' `unit` attributes removed (only variables have one).
fn for_fmi_schema_0_8(fmu: &Path) {
    use std::io::{Read as _, Write as _};
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).expect("open")).expect("zip");
    let mut entries = Vec::new();
    for i in 0..zip.len() {
        let mut e = zip.by_index(i).expect("entry");
        let mut bytes = Vec::new();
        e.read_to_end(&mut bytes).expect("read entry");
        if e.name() == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).expect("utf-8");
            assert!(
                xml.contains(" K=\""),
                "the finger and PID use kelvin exponents"
            );
            let xml = xml.replace(" K=\"", " k=\"").replace(" A=\"", " a=\"");
            bytes = without_attribute(&xml, "unit").into_bytes();
        }
        entries.push((e.name().to_string(), bytes));
    }
    let mut out = zip::ZipWriter::new(std::fs::File::create(fmu).expect("create"));
    for (name, bytes) in entries {
        out.start_file(name, zip::write::SimpleFileOptions::default())
            .expect("start entry");
        out.write_all(&bytes).expect("write entry");
    }
    out.finish().expect("finish zip");
}

/// `xml` without any ` name="..."` attribute.
fn without_attribute(xml: &str, name: &str) -> String {
    let needle = format!(" {name}=\"");
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(i) = rest.find(&needle) {
        out.push_str(&rest[..i]);
        let after = &rest[i + needle.len()..];
        let end = after.find('"').expect("closing quote");
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    out
}

// SmaFinger value references (sma_models::finger)
const T_WIRE: u32 = 0;
const PHI: u32 = 10;
const XI: u32 = 11;
const SIGMA: u32 = 12;
const PHI0: u32 = 122;
// SmaPid (sma_models::pid)
const PHI_REF: u32 = 0;
const PID_PHI: u32 = 1;
const T_CMD: u32 = 10;

/// T_wire staircase with reversals: heating, partial cooling, reheating.
fn t_wire(t: f64) -> f64 {
    const LEVELS: [f64; 6] = [23.0, 85.0, 60.0, 95.0, 45.0, 75.0];
    LEVELS[((t / 0.5) as usize).min(LEVELS.len() - 1)]
}

fn run_fmi2(input: u32, u: impl Fn(f64) -> f64, outputs: &[u32], n: usize, h: f64) -> Vec<u64> {
    let fmu: Fmi2Import =
        fmi::import::from_path(fmu_dir().join("fmi2/SmaFinger.fmu")).expect("import FMI 2.0");
    let mut inst = fmu
        .instantiate_cs("finger2", false, false)
        .expect("instantiate");
    inst.set_real(&[PHI0], &[20.0]).expect("phi0");
    inst.setup_experiment(None, 0.0, None).expect("setup");
    inst.enter_initialization_mode().expect("enter");
    inst.exit_initialization_mode().expect("exit");
    let mut bits = Vec::new();
    for k in 0..n {
        let t = k as f64 * h;
        inst.set_real(&[input], &[u(t)]).expect("input");
        inst.do_step(t, h, true).expect("fmi2DoStep");
        let mut out = vec![0.0; outputs.len()];
        inst.get_real(outputs, &mut out).expect("outputs");
        bits.extend(out.iter().map(|x| x.to_bits()));
    }
    inst.terminate().expect("terminate");
    bits
}

fn run_fmi3(input: u32, u: impl Fn(f64) -> f64, outputs: &[u32], n: usize, h: f64) -> Vec<u64> {
    let fmu: Fmi3Import =
        fmi::import::from_path(fmu_dir().join("fmi3/SmaFinger.fmu")).expect("import FMI 3.0");
    let mut inst = fmu
        .instantiate_cs("finger3", false, false, false, false, &[])
        .expect("fmi3InstantiateCoSimulation");
    assert_eq!(inst.get_version(), "3.0");
    inst.set_float64(&[PHI0], &[20.0]).expect("phi0");
    inst.enter_initialization_mode(None, 0.0, None)
        .expect("enter");
    inst.exit_initialization_mode().expect("exit");
    let mut bits = Vec::new();
    for k in 0..n {
        let t = k as f64 * h;
        inst.set_float64(&[input], &[u(t)]).expect("input");
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        inst.do_step(
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
        .expect("fmi3DoStep");
        assert!(!event && !terminate && !early, "out-arguments at t = {t}");
        assert_eq!(last, t + h);
        let mut out = vec![0.0; outputs.len()];
        inst.get_float64(outputs, &mut out).expect("outputs");
        bits.extend(out.iter().map(|x| x.to_bits()));
    }
    inst.terminate().expect("terminate");
    bits
}

#[test]
fn finger_staircase_is_the_same_through_both_versions() {
    let (n, h) = (3000, 1e-3);
    let outputs = [PHI, XI, SIGMA];
    let a = run_fmi2(T_WIRE, t_wire, &outputs, n, h);
    let b = run_fmi3(T_WIRE, t_wire, &outputs, n, h);
    assert_eq!(a.len(), n * outputs.len());
    assert!(a == b, "FMI 3.0 differs from FMI 2.0");
    let phi: Vec<f64> = a.iter().step_by(3).map(|b| f64::from_bits(*b)).collect();
    let (lo, hi) = phi
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(*x), h.max(*x)));
    assert!(hi - lo > 5.0, "the staircase moved the finger: {lo}..{hi}");
}

/// SmaPid's `strategy` (Integer: 0 = paper, 1 = tracking)
const PID_STRATEGY: u32 = 210;

#[test]
fn pid_fmi3_commands_more_heat_when_the_finger_hangs_low() {
    let fmu: Fmi3Import =
        fmi::import::from_path(fmu_dir().join("fmi3/SmaPid.fmu")).expect("import FMI 3.0");
    let mut inst = fmu
        .instantiate_cs("pid3", false, false, false, false, &[])
        .expect("instantiate");
    inst.set_float64(&[PHI_REF, PID_PHI], &[10.0, 10.0])
        .expect("start values");
    // the paper's PID (the sign convention of its gains); the default is the tracking strategy
    inst.set_int32(&[PID_STRATEGY], &[0]).expect("strategy");
    inst.enter_initialization_mode(None, 0.0, None)
        .expect("enter");
    inst.exit_initialization_mode().expect("exit");
    let step = |inst: &mut fmi::fmi3::instance::InstanceCS, t: &mut f64| {
        for _ in 0..10 {
            let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
            inst.do_step(*t, 0.01, true, &mut e, &mut term, &mut early, &mut last)
                .expect("fmi3DoStep");
            *t = last;
        }
    };
    let mut t = 0.0;
    step(&mut inst, &mut t);
    let mut on_target = [0.0];
    inst.get_float64(&[T_CMD], &mut on_target).expect("T_cmd");
    inst.set_float64(&[PID_PHI], &[15.0]).expect("phi");
    step(&mut inst, &mut t);
    let mut low = [0.0];
    inst.get_float64(&[T_CMD], &mut low).expect("T_cmd");
    assert!(
        low[0] > on_target[0],
        "T_cmd {} vs {}",
        low[0],
        on_target[0]
    );
    assert!((t - 0.2).abs() < 1e-12, "lastSuccessfulTime chained to {t}");
    inst.terminate().expect("terminate");
}
