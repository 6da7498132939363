//! Checks on the shared library before it goes into an FMU.

use std::path::Path;

use crate::error::Error;

const ELF_MAGIC: &[u8; 4] = b"\x7fELF";

/// The bytes of `so`, after checking that it is an ELF file containing `guid`: the export
/// layer compares the master's GUID with the one compiled in, so a binary without this
/// declaration's GUID would refuse every instantiation of the FMU we are about to write.
pub fn read_verified_library(so: &Path, model: &str, guid: &str) -> Result<Vec<u8>, Error> {
    let bytes =
        std::fs::read(so).map_err(Error::io(format!("reading the library {}", so.display())))?;
    if !bytes.starts_with(ELF_MAGIC) {
        return Err(Error::NotElf(so.to_path_buf()));
    }
    if !contains(&bytes, guid.as_bytes()) {
        return Err(Error::StaleBinary {
            so: so.to_path_buf(),
            model: model.to_string(),
            guid: guid.to_string(),
        });
    }
    Ok(bytes)
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    !needle.is_empty() && haystack.windows(needle.len()).any(|w| w == needle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_needle() {
        assert!(contains(b"..{abc}..", b"{abc}"));
        assert!(!contains(b"..{abd}..", b"{abc}"));
        assert!(!contains(b"abc", b""));
    }
}
