//! FMU archives: unzipped into a fresh temporary folder (removed on drop) or
//! into a folder of the caller's.
use std::io::{Read, Seek};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// An FMU unpacked into a temporary folder, removed on drop.
pub struct Unpacked {
    pub dir: PathBuf,
    /// The text of its modelDescription.xml.
    pub model_description: String,
}

impl Unpacked {
    /// Unpacks the `.fmu` at `path` into a fresh temporary folder.
    pub fn fmu(path: &Path) -> Result<Unpacked, String> {
        let file = std::fs::File::open(path)
            .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("fourbar-fmu-{}-{n}", std::process::id()));
        // Removed on drop, also if what follows fails.
        let mut unpacked = Unpacked {
            dir,
            model_description: String::new(),
        };
        extract(file, &unpacked.dir).map_err(|e| format!("{}: {e}", path.display()))?;
        unpacked.model_description = model_description(&unpacked.dir)?;
        Ok(unpacked)
    }
}

impl Drop for Unpacked {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// Extracts the zip archive `archive` into `dir`.
pub fn extract(archive: impl Read + Seek, dir: &Path) -> Result<(), String> {
    let mut archive =
        zip::ZipArchive::new(archive).map_err(|e| format!("not a zip archive: {e}"))?;
    archive
        .extract(dir)
        .map_err(|e| format!("cannot unpack into {}: {e}", dir.display()))
}

/// The text of the modelDescription.xml of the FMU unpacked in `dir`.
pub fn model_description(dir: &Path) -> Result<String, String> {
    std::fs::read_to_string(dir.join("modelDescription.xml"))
        .map_err(|e| format!("the FMU has no readable modelDescription.xml: {e}"))
}

/// A file:// URI of a local folder (fmi2Instantiate's fmuResourceLocation),
/// percent-encoded: `C:\x y` is `file:///C:/x%20y`.
pub fn file_uri(path: &Path) -> String {
    let path = path.to_string_lossy().replace('\\', "/");
    let mut uri = String::from(if path.starts_with('/') {
        "file://"
    } else {
        "file:///" // C:/...
    });
    for b in path.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b':' | b'-' | b'_' | b'.' | b'~' => {
                uri.push(b as char)
            }
            _ => uri.push_str(&format!("%{b:02X}")),
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    #[test]
    fn file_uris_are_absolute_and_percent_encoded() {
        use super::file_uri;
        use std::path::Path;
        assert_eq!(file_uri(Path::new("/tmp/a b/r")), "file:///tmp/a%20b/r");
        assert_eq!(file_uri(Path::new("C:\\x y\\r")), "file:///C:/x%20y/r");
    }
}
