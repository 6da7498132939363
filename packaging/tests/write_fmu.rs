//! `write_fmu_at` on a fake library, in both standards: archive layout, modes, the GUID (FMI
//! 2.0) or instantiation token (FMI 3.0), and the refusals.

use std::io::Read as _;
use std::path::{Path, PathBuf};

use fmi_core::decl::uuid_str as guid_str;
use model_description::Generation;
use model_description::sample::{FINGER_LIKE, PID_LIKE};
use packaging::Error;
use packaging::fmu::{FmiVersion, write_fmu_at};

/// A fresh directory for one test, removed when the test ends.
struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn scratch(test: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("packaging-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    Scratch(dir)
}

/// Bytes that pass for a shared library: the ELF magic, then `payload`.
fn fake_library(dir: &std::path::Path, payload: &[u8]) -> PathBuf {
    let path = dir.join("libfake.so");
    let mut bytes = b"\x7fELF\x02\x01\x01".to_vec();
    bytes.extend_from_slice(payload);
    std::fs::write(&path, bytes).expect("write fake library");
    path
}

fn generation() -> Generation {
    Generation::at(1_700_000_000).expect("representable")
}

/// The identity `decl` hashes to in FMI 2.0 (the GUID).
fn guid(decl: &fmi_core::decl::ModelDecl) -> [u8; 39] {
    FmiVersion::Fmi2.identity(decl)
}

/// The FMU of `version` for the finger-like declaration with `guid`, the library `so` and
/// the page's assumptions `doc`, at a fixed generation time.
fn pack_as(
    version: FmiVersion,
    guid: &[u8; 39],
    so: &Path,
    doc: &str,
    out: &Path,
) -> Result<(), Error> {
    write_fmu_at(version, &FINGER_LIKE, guid, so, doc, out, &generation())
}

/// [`pack_as`] FMI 2.0.
fn pack(guid: &[u8; 39], so: &Path, doc: &str, out: &Path) -> Result<(), Error> {
    pack_as(FmiVersion::Fmi2, guid, so, doc, out)
}

#[test]
fn writes_the_three_entries_with_modes() {
    let dir = scratch("layout");
    let g = guid(&FINGER_LIKE);
    let so = fake_library(&dir, guid_str(&g).as_bytes());
    let out = dir.join("SmaFinger.fmu");
    pack(&g, &so, "Assumed.", &out).unwrap_or_else(|e| panic!("{e}"));

    let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).expect("open")).expect("zip");
    let names: Vec<String> = zip.file_names().map(str::to_string).collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/SmaFinger.so",
            "documentation/index.html"
        ]
    );
    let modes: Vec<u32> = (0..zip.len())
        .map(|i| zip.by_index(i).expect("entry").unix_mode().expect("mode") & 0o777)
        .collect();
    assert_eq!(modes, [0o644, 0o755, 0o644]);
    for i in 0..zip.len() {
        assert_eq!(
            zip.by_index(i).expect("entry").compression(),
            zip::CompressionMethod::Deflated
        );
    }
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .expect("xml")
        .read_to_string(&mut xml)
        .expect("utf-8");
    assert!(xml.contains(&format!("guid=\"{}\"", guid_str(&g))));
    assert!(xml.contains("generationDateAndTime=\"2023-11-14T22:13:20Z\""));
    assert!(!dir.join("SmaFinger.fmu.partial").exists());
}

#[test]
fn same_inputs_give_the_same_bytes() {
    let dir = scratch("reproducible");
    let g = guid(&FINGER_LIKE);
    let so = fake_library(&dir, guid_str(&g).as_bytes());
    let (a, b) = (dir.join("a.fmu"), dir.join("b.fmu"));
    for out in [&a, &b] {
        pack(&g, &so, "", out).expect("written");
    }
    assert_eq!(std::fs::read(a).ok(), std::fs::read(b).ok());
}

#[test]
fn a_library_without_the_guid_is_stale() {
    let dir = scratch("stale");
    let g = guid(&FINGER_LIKE);
    let so = fake_library(&dir, guid_str(&guid(&PID_LIKE)).as_bytes());
    let out = dir.join("SmaFinger.fmu");
    let err = pack(&g, &so, "", &out);
    assert!(matches!(err, Err(Error::StaleBinary { .. })), "{err:?}");
    assert!(!out.exists(), "no FMU is written for a stale library");
}

#[test]
fn a_guid_of_another_declaration_is_refused() {
    let dir = scratch("mismatch");
    let wrong = guid(&PID_LIKE);
    let so = fake_library(&dir, guid_str(&wrong).as_bytes());
    let err = pack(&wrong, &so, "", &dir.join("x.fmu"));
    assert!(matches!(err, Err(Error::GuidMismatch { .. })), "{err:?}");
}

#[test]
fn a_file_that_is_not_elf_is_refused() {
    let dir = scratch("not-elf");
    let g = guid(&FINGER_LIKE);
    let so = dir.join("libfake.so");
    std::fs::write(&so, guid_str(&g)).expect("write");
    let err = pack(&g, &so, "", &dir.join("x.fmu"));
    assert!(matches!(err, Err(Error::NotElf(_))), "{err:?}");
}

#[test]
fn writes_the_fmi3_layout_with_the_token() {
    let dir = scratch("layout3");
    let g = FmiVersion::Fmi3.identity(&FINGER_LIKE);
    let so = fake_library(&dir, guid_str(&g).as_bytes());
    let out = dir.join("SmaFinger.fmu");
    pack_as(FmiVersion::Fmi3, &g, &so, "Assumed.", &out).unwrap_or_else(|e| panic!("{e}"));
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).expect("open")).expect("zip");
    let names: Vec<String> = zip.file_names().map(str::to_string).collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/x86_64-linux/SmaFinger.so",
            "documentation/index.html"
        ]
    );
    let modes: Vec<u32> = (0..zip.len())
        .map(|i| zip.by_index(i).expect("entry").unix_mode().expect("mode") & 0o777)
        .collect();
    assert_eq!(modes, [0o644, 0o755, 0o644]);
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .expect("xml")
        .read_to_string(&mut xml)
        .expect("utf-8");
    assert!(xml.contains(r#"fmiVersion="3.0""#));
    assert!(xml.contains(&format!("instantiationToken=\"{}\"", guid_str(&g))));
    let mut html = String::new();
    zip.by_name("documentation/index.html")
        .expect("html")
        .read_to_string(&mut html)
        .expect("utf-8");
    assert!(html.contains("FMI 3.0 Co-Simulation FMU"));
    assert!(html.contains("<td>Float64</td>"), "FMI 3.0 type names");
}

#[test]
fn a_library_without_the_token_is_stale() {
    let dir = scratch("stale3");
    let (g, pid) = (
        FmiVersion::Fmi3.identity(&FINGER_LIKE),
        FmiVersion::Fmi3.identity(&PID_LIKE),
    );
    let so = fake_library(&dir, guid_str(&pid).as_bytes());
    let out = dir.join("SmaFinger.fmu");
    let err = pack_as(FmiVersion::Fmi3, &g, &so, "", &out);
    assert!(matches!(err, Err(Error::StaleBinary { .. })), "{err:?}");
    assert!(!out.exists());
    let err = pack_as(FmiVersion::Fmi3, &pid, &so, "", &out);
    assert!(matches!(err, Err(Error::GuidMismatch { .. })), "{err:?}");
}
