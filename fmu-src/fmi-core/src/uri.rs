//! `fmuResourceLocation` → a directory path.
//!
//! Masters send every spelling of a file URI: `file:///abs` (RFC 8089, fmpy via pathlib),
//! `file:/abs` (Java-style, some FMIL versions), `file://localhost/abs`, with or without a
//! trailing slash, percent-encoded (`%20`). The path is decoded, not prefix-chopped.

use std::path::PathBuf;

/// The resource directory named by `uri`. `Ok(None)` for an empty URI (no resources).
pub fn resource_dir(uri: &str) -> Result<Option<PathBuf>, String> {
    let uri = uri.trim();
    if uri.is_empty() {
        return Ok(None);
    }
    // Not a URI, but some masters pass a plain absolute path: take it verbatim.
    if uri.starts_with('/') {
        let mut bytes = uri.as_bytes().to_vec();
        while bytes.len() > 1 && bytes.last() == Some(&b'/') {
            bytes.pop();
        }
        return Ok(Some(to_path(bytes)?));
    }
    let Some((scheme, rest)) = uri.split_once(':') else {
        return Err(format!(
            "resource location \"{uri}\" is not a URI (no scheme)"
        ));
    };
    if !scheme.eq_ignore_ascii_case("file") {
        return Err(format!(
            "resource location \"{uri}\" has scheme \"{scheme}\"; only file: URIs are supported"
        ));
    }
    // A query or fragment is not part of the path; a literal '?' or '#' would be %-encoded.
    let rest = rest.split(['?', '#']).next().unwrap_or_default();
    let path = match rest.strip_prefix("//") {
        Some(after) => {
            // file://<authority>/<path>
            let (authority, path) = match after.find('/') {
                Some(i) => after.split_at(i),
                None => (after, ""),
            };
            if !(authority.is_empty() || authority.eq_ignore_ascii_case("localhost")) {
                return Err(format!(
                    "resource location \"{uri}\" names host \"{authority}\"; only local files are supported"
                ));
            }
            path
        }
        None => rest,
    };
    if !path.starts_with('/') {
        return Err(format!(
            "resource location \"{uri}\" is not an absolute file URI"
        ));
    }
    let decoded = percent_decode(path).map_err(|e| format!("resource location \"{uri}\": {e}"))?;
    Ok(Some(to_path(decoded)?))
}

fn percent_decode(s: &str) -> Result<Vec<u8>, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = |c: u8| (c as char).to_digit(16);
            match (
                b.get(i + 1).copied().and_then(hex),
                b.get(i + 2).copied().and_then(hex),
            ) {
                (Some(hi), Some(lo)) => out.push((hi * 16 + lo) as u8),
                _ => return Err(format!("invalid percent escape at byte {i}")),
            }
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    if out.contains(&0) {
        return Err("the path contains a NUL byte".into());
    }
    // "/dir/" and "/dir" name the same directory; keep "/" itself.
    while out.len() > 1 && out.last() == Some(&b'/') {
        out.pop();
    }
    Ok(out)
}

#[cfg(unix)]
fn to_path(bytes: Vec<u8>) -> Result<PathBuf, String> {
    use std::os::unix::ffi::OsStringExt;
    Ok(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn to_path(bytes: Vec<u8>) -> Result<PathBuf, String> {
    let s = String::from_utf8(bytes).map_err(|_| "the path is not UTF-8".to_string())?;
    // file:///C:/dir → C:/dir
    let b = s.as_bytes();
    let drive = b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':';
    Ok(PathBuf::from(if drive { &s[1..] } else { &s[..] }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(uri: &str) -> PathBuf {
        resource_dir(uri).unwrap().unwrap()
    }

    #[test]
    fn accepts_every_spelling_of_a_local_file_uri() {
        let want = PathBuf::from("/tmp/fmu dir/resources");
        for uri in [
            "file:///tmp/fmu%20dir/resources",
            "file:///tmp/fmu%20dir/resources/",
            "file:/tmp/fmu%20dir/resources",
            "file://localhost/tmp/fmu%20dir/resources",
            "FILE://LOCALHOST/tmp/fmu%20dir/resources//",
            "file:///tmp/fmu dir/resources",
            "file:///tmp/fmu%20dir/resources?x=1",
            "  file:///tmp/fmu%20dir/resources\n",
        ] {
            assert_eq!(dir(uri), want, "{uri}");
        }
        assert_eq!(dir("file:///"), PathBuf::from("/"));
        assert_eq!(dir("file:///a%2Fb%c3%a9"), PathBuf::from("/a/bé"));
        // a plain path is taken verbatim (no percent-decoding)
        assert_eq!(dir("/tmp/a%20b/"), PathBuf::from("/tmp/a%20b"));
    }

    #[test]
    fn empty_is_no_resources() {
        assert_eq!(resource_dir("").unwrap(), None);
    }

    #[test]
    fn rejects_what_is_not_a_local_absolute_path() {
        for uri in [
            "relative/x",
            "http://example.com/x",
            "file://server/share/x",
            "file:relative/x",
            "file:///bad%2",
            "file:///bad%zz",
            "file:///nul%00",
        ] {
            assert!(resource_dir(uri).is_err(), "{uri}");
        }
    }
}
