//! Writes one `.fmu`: modelDescription.xml, binaries/linux64/<modelIdentifier>.so (FMI 3.0:
//! binaries/x86_64-linux/) and documentation/index.html, deflated, with Unix modes and
//! reproducible timestamps.

use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use fmi_core::decl::{ModelDecl, uuid_str};
use model_description::{Generation, model_description_xml};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::binary::{read_verified_library, read_verified_library_for};
use crate::docs::{index_html, index_html_fmi3};
use crate::error::Error;
use crate::platform::Platform;

/// One file inside the archive.
struct Entry {
    path: String,
    bytes: Vec<u8>,
    mode: u32,
}

/// The FMU of `version` for `decl` with the one x86_64 Linux library at `so_path` (checked
/// to carry `guid`, the version's [`FmiVersion::identity`], but not for its format: the
/// archive tests pack a fake library), written to `out`. `doc_extra` is the "Assumptions"
/// text of the documentation page; the generation tool and time are `generation`'s.
pub fn write_fmu_at(
    version: FmiVersion,
    decl: &ModelDecl,
    guid: &[u8; 39],
    so_path: &Path,
    doc_extra: &str,
    out: &Path,
    generation: &Generation,
) -> Result<(), Error> {
    let (guid, xml, page) = version.describe(decl, guid, doc_extra, &[], generation)?;
    let library = read_verified_library(so_path, decl.model_identifier, guid)?;
    let path = platform_library_path(version, Platform::LinuxX86_64, decl);
    let entries = fmu_entries(xml, vec![(path, library)], page, Vec::new());
    write_zip_atomically(out, &entries, zip_time(generation))
}

/// The FMI version of an archive [`write_fmu_platforms`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

impl FmiVersion {
    /// The identity `decl` hashes to in this version: the FMI 2.0 GUID, or the FMI 3.0
    /// instantiation token (which hashes the FMI 3.0 declaration, so the two differ).
    pub fn identity(self, decl: &ModelDecl) -> [u8; 39] {
        match self {
            FmiVersion::Fmi2 => fmi2::guid(decl),
            FmiVersion::Fmi3 => fmi3::decl3::token(decl),
        }
    }

    /// The identity as text after checking `guid` is this version's ([`FmiVersion::identity`]),
    /// the modelDescription.xml and the documentation page (linking `documents`).
    fn describe<'g>(
        self,
        decl: &ModelDecl,
        guid: &'g [u8; 39],
        doc_extra: &str,
        documents: &[&str],
        generation: &Generation,
    ) -> Result<(&'g str, String, String), Error> {
        let guid = verified(decl, guid, self.identity(decl))?;
        Ok(match self {
            FmiVersion::Fmi2 => (
                guid,
                model_description_xml(decl, guid, generation)?,
                index_html(decl, guid, doc_extra, documents),
            ),
            FmiVersion::Fmi3 => (
                guid,
                model_description::fmi3::model_description_xml(decl, guid, generation)?,
                index_html_fmi3(decl, guid, doc_extra, documents),
            ),
        })
    }
}

/// One platform's library for an FMU.
pub struct Binary {
    pub platform: Platform,
    pub path: PathBuf,
}

/// A file the FMU carries beside its XML, binaries and documentation page (the reference
/// result under `extra/`).
pub struct ExtraFile {
    /// path inside the archive, `/`-separated
    pub path: String,
    pub bytes: Vec<u8>,
}

/// What goes into a multi-platform FMU.
pub struct Archive<'a> {
    pub version: FmiVersion,
    pub decl: &'a ModelDecl,
    /// the identity compiled into the libraries, checked again here against
    /// [`FmiVersion::identity`]
    pub guid: &'a [u8; 39],
    /// one library per platform, each put in its platform's folder
    pub binaries: Vec<Binary>,
    pub extras: Vec<ExtraFile>,
    /// the "Assumptions" text of the documentation page
    pub doc_extra: &'a str,
}

/// The multi-platform FMU: the XML of `archive.version`, each library in its platform's
/// folder (checked to be that platform's format and to carry the GUID), the documentation
/// page and the extra files.
pub fn write_fmu_platforms(
    archive: Archive<'_>,
    out: &Path,
    generation: &Generation,
) -> Result<(), Error> {
    let decl = archive.decl;
    let documents: Vec<&str> = archive.extras.iter().map(|e| e.path.as_str()).collect();
    let (guid, xml, page) = archive.version.describe(
        decl,
        archive.guid,
        archive.doc_extra,
        &documents,
        generation,
    )?;
    let mut libraries = Vec::new();
    for b in &archive.binaries {
        let bytes = read_verified_library_for(&b.path, b.platform, decl.model_identifier, guid)?;
        let path = platform_library_path(archive.version, b.platform, decl);
        libraries.push((path, bytes));
    }
    let entries = fmu_entries(xml, libraries, page, archive.extras);
    write_zip_atomically(out, &entries, zip_time(generation))
}

/// `binaries/<folder>/<modelIdentifier>.<ext>` of `platform` in an FMU of `version`.
pub fn platform_library_path(version: FmiVersion, platform: Platform, decl: &ModelDecl) -> String {
    let folder = match version {
        FmiVersion::Fmi2 => platform.fmi2_folder(),
        FmiVersion::Fmi3 => platform.fmi3_folder(),
    };
    format!(
        "binaries/{folder}/{}.{}",
        decl.model_identifier,
        platform.extension()
    )
}

/// The files of an FMU of either version, with their Unix modes: the XML, the libraries,
/// the documentation page, then the extra files.
fn fmu_entries(
    xml: String,
    libraries: Vec<(String, Vec<u8>)>,
    index_html: String,
    extras: Vec<ExtraFile>,
) -> Vec<Entry> {
    let mut entries = vec![Entry {
        path: "modelDescription.xml".into(),
        bytes: xml.into_bytes(),
        mode: 0o644,
    }];
    for (path, bytes) in libraries {
        entries.push(Entry {
            path,
            bytes,
            mode: 0o755,
        });
    }
    entries.push(Entry {
        path: "documentation/index.html".into(),
        bytes: index_html.into_bytes(),
        mode: 0o644,
    });
    for e in extras {
        entries.push(Entry {
            path: e.path,
            bytes: e.bytes,
            mode: 0o644,
        });
    }
    entries
}

/// The GUID (or token) as text, after checking it is the one the declaration hashes to
/// (`expected`): the table could otherwise pair a model's DECL with another model's GUID.
fn verified<'g>(
    decl: &ModelDecl,
    guid: &'g [u8; 39],
    expected: [u8; 39],
) -> Result<&'g str, Error> {
    if *guid != expected {
        return Err(Error::GuidMismatch {
            model: decl.model_identifier.to_string(),
            given: uuid_str(guid).to_string(),
            expected: uuid_str(&expected).to_string(),
        });
    }
    Ok(uuid_str(guid))
}

/// Zip (DOS) times cover 1980..=2107; outside that the format's own minimum is used.
fn zip_time(generation: &Generation) -> DateTime {
    let t = generation.date_time;
    DateTime::from_date_and_time(t.year, t.month, t.day, t.hour, t.minute, t.second)
        .unwrap_or_default()
}

/// Writes next to `out` and renames, so a failure never leaves a truncated `.fmu` that a
/// later test run would pick up.
fn write_zip_atomically(out: &Path, entries: &[Entry], time: DateTime) -> Result<(), Error> {
    let partial = partial_path(out);
    let result = write_zip(&partial, entries, time).and_then(|()| {
        std::fs::rename(&partial, out).map_err(Error::io(format!(
            "renaming {} to {}",
            partial.display(),
            out.display()
        )))
    });
    if result.is_err() {
        // Best effort: the error that matters is the one we return.
        let _ = std::fs::remove_file(&partial);
    }
    result
}

fn partial_path(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    out.with_file_name(name)
}

fn write_zip(path: &Path, entries: &[Entry], time: DateTime) -> Result<(), Error> {
    let zip_err = |source| Error::Zip {
        path: path.to_path_buf(),
        source,
    };
    let file = File::create(path).map_err(Error::io(format!("creating {}", path.display())))?;
    let mut zip = ZipWriter::new(file);
    for e in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(time)
            .unix_permissions(e.mode);
        zip.start_file(e.path.as_str(), options).map_err(zip_err)?;
        zip.write_all(&e.bytes).map_err(Error::io(format!(
            "writing {} into {}",
            e.path,
            path.display()
        )))?;
    }
    let file = zip.finish().map_err(zip_err)?;
    file.sync_all()
        .map_err(Error::io(format!("flushing {}", path.display())))
}
