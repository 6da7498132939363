//! `write_fmu_at` for FMI 3.0 on a fake library: the FMI 3.0 archive layout, the token, the
//! refusals.

use std::io::Read as _;
use std::path::{Path, PathBuf};

use fmi_core::decl::uuid_str as guid_str;
use fmi3::decl3::token as guid;
use model_description::Generation;
use model_description::sample::{FINGER_LIKE, PID_LIKE};
use packaging::Error;
use packaging::fmu::{FmiVersion, write_fmu_at};

fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("packaging3-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

fn fake_library(dir: &std::path::Path, payload: &[u8]) -> PathBuf {
    let path = dir.join("libfake3.so");
    let mut bytes = b"\x7fELF\x02\x01\x01".to_vec();
    bytes.extend_from_slice(payload);
    std::fs::write(&path, bytes).expect("write fake library");
    path
}

fn generation() -> Generation {
    Generation::at(1_700_000_000).expect("representable")
}

/// The FMI 3.0 FMU of the finger-like declaration with `guid`, the library `so` and the page's
/// assumptions `doc`, at a fixed generation time.
fn pack(guid: &[u8; 39], so: &Path, doc: &str, out: &Path) -> Result<(), Error> {
    write_fmu_at(
        FmiVersion::Fmi3,
        &FINGER_LIKE,
        guid,
        so,
        doc,
        out,
        &generation(),
    )
}

#[test]
fn writes_the_fmi3_layout_with_the_token() {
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
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_library_without_the_token_is_stale() {
    let dir = scratch("stale");
    let g = guid(&FINGER_LIKE);
    let so = fake_library(&dir, guid_str(&guid(&PID_LIKE)).as_bytes());
    let out = dir.join("SmaFinger.fmu");
    let err = pack(&g, &so, "", &out);
    assert!(matches!(err, Err(Error::StaleBinary { .. })), "{err:?}");
    assert!(!out.exists());
    let err = pack(&guid(&PID_LIKE), &so, "", &out);
    assert!(matches!(err, Err(Error::GuidMismatch { .. })), "{err:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
