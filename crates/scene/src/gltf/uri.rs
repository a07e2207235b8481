//! Buffer URIs: `data:` URIs, and relative files inside the asset's folder, nothing else.

use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// Decodes standard base64 (with optional `=` padding; no whitespace).
pub fn decode_base64(s: &str) -> Result<Vec<u8>, String> {
    let s = s.trim_end_matches('=');
    let mut out = Vec::with_capacity(s.len() / 4 * 3 + 3);
    let (mut acc, mut bits) = (0u32, 0u32);
    for (i, c) in s.bytes().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => return Err(format!("invalid base64 character {:?} at {i}", c as char)),
        };
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    if bits >= 6 {
        return Err("truncated base64 data".into());
    }
    Ok(out)
}

fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s.get(i + 1..i + 3).ok_or("truncated %-escape")?;
            out.push(u8::from_str_radix(hex, 16).map_err(|_| format!("invalid %-escape %{hex}"))?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "the decoded path is not UTF-8".to_string())
}

/// The data of a `data:` URI (base64 only).
fn data_uri(uri: &str) -> Result<Vec<u8>, String> {
    let rest = &uri["data:".len()..];
    let (header, payload) = rest.split_once(',').ok_or("data URI without ','")?;
    if !header.ends_with(";base64") {
        return Err("only base64 data URIs are supported".into());
    }
    decode_base64(payload)
}

/// The relative path a URI names inside `dir`, or why it is refused.
pub fn relative_path(uri: &str, dir: &Path) -> Result<PathBuf, String> {
    let scheme_end = uri.find([':', '/', '?', '#']);
    if scheme_end.is_some_and(|i| uri.as_bytes()[i] == b':') {
        return Err(format!("URI `{uri}` has a scheme; only data: URIs and relative paths are allowed"));
    }
    let decoded = percent_decode(uri)?;
    if decoded.starts_with('/') || decoded.starts_with('\\') || decoded.contains(':') {
        return Err(format!("URI `{uri}` is an absolute path; only paths relative to the asset are allowed"));
    }
    let rel = Path::new(&decoded);
    if decoded.split(['/', '\\']).any(|c| c == "..")
        || rel.components().any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
    {
        return Err(format!("URI `{uri}` leaves the asset's folder"));
    }
    Ok(dir.join(rel))
}

/// The bytes a buffer URI names: a `data:` URI, or a relative file inside `dir` (after
/// resolving symbolic links, it must still be inside `dir`), of which at most `most` bytes are
/// read.
pub fn resolve(uri: &str, dir: &Path, most: u64) -> Result<Vec<u8>, String> {
    if uri.starts_with("data:") {
        return data_uri(uri);
    }
    let path = relative_path(uri, dir)?;
    let real = path.canonicalize().map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
    let real_dir = dir.canonicalize().map_err(|e| format!("cannot read folder `{}`: {e}", dir.display()))?;
    if !real.starts_with(&real_dir) {
        return Err(format!("URI `{uri}` leads outside the asset's folder (through a link)"));
    }
    let cannot = |e: std::io::Error| format!("cannot read `{}`: {e}", path.display());
    let mut bytes = Vec::new();
    std::fs::File::open(&real).and_then(|f| f.take(most).read_to_end(&mut bytes)).map_err(cannot)?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips_known_strings() {
        assert_eq!(decode_base64("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(decode_base64("aGVsbG8h").unwrap(), b"hello!");
        assert_eq!(decode_base64("AAEC/w==").unwrap(), [0, 1, 2, 255]);
        assert!(decode_base64("a*==").is_err());
        assert!(decode_base64("a").is_err());
    }

    #[cfg(unix)]
    #[test]
    fn links_out_of_the_folder_are_refused() {
        let root = std::env::temp_dir().join(format!("kappa-uri-{}", std::process::id()));
        let (inside, outside) = (root.join("asset"), root.join("secret"));
        std::fs::create_dir_all(&inside).unwrap();
        std::fs::create_dir_all(&outside).unwrap();
        std::fs::write(outside.join("data.bin"), [1, 2, 3]).unwrap();
        std::fs::write(inside.join("ok.bin"), [4, 5]).unwrap();
        let _ = std::os::unix::fs::symlink(outside.join("data.bin"), inside.join("link.bin"));
        assert_eq!(resolve("ok.bin", &inside, u64::MAX).unwrap(), [4, 5]);
        let err = resolve("link.bin", &inside, u64::MAX).unwrap_err();
        assert!(err.contains("through a link"), "{err}");
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn uris_that_leave_the_folder_are_refused() {
        let d = Path::new("/tmp/x");
        for bad in [
            "../a.bin",
            "sub/../../a.bin",
            "/etc/passwd",
            "http://example.com/a.bin",
            "file:///a",
            "C:/a.bin",
            "%2e%2e/a.bin",
            "a/..\\..\\b",
        ] {
            assert!(relative_path(bad, d).is_err(), "{bad}");
        }
        assert_eq!(relative_path("sub/a%20b.bin", d).unwrap(), d.join("sub/a b.bin"));
    }
}
