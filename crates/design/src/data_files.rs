//! Where a rocket file's data files (drag tables, soundings) come from: a folder on disk
//! for the CLI; bytes handed over by a caller (Python, a browser page) otherwise.

use std::collections::BTreeMap;
use std::path::Path;

/// Largest data file read, bytes.
pub const MAX_DATA_FILE_BYTES: u64 = 64 << 20;

/// The text of the data files a rocket file names. The error says why, without the file's
/// name (the caller adds it and the key).
pub trait DataFiles {
    /// The text of the file `name` (as the rocket file writes it).
    fn read(&self, name: &str) -> Result<String, String>;
}

/// Data files relative to a folder (the rocket file's).
#[derive(Debug, Clone, Copy)]
pub struct Folder<'a>(pub &'a Path);

impl DataFiles for Folder<'_> {
    fn read(&self, name: &str) -> Result<String, String> {
        let path = self.0.join(name);
        if std::fs::metadata(&path).is_ok_and(|m| m.len() > MAX_DATA_FILE_BYTES) {
            return Err("larger than 64 MiB".into());
        }
        std::fs::read(&path)
            .map(|bytes| String::from_utf8_lossy(&bytes).into_owned())
            .map_err(|error| format!("cannot read {}: {error}", path.display()))
    }
}

/// Data files held in memory, by name.
///
/// ```
/// use thrust_design::{DataFiles, InMemory};
/// let files = InMemory::from([("drag.csv".to_string(), b"0.1,0.5\n".to_vec())]);
/// assert_eq!(files.read("drag.csv").as_deref(), Ok("0.1,0.5\n"));
/// assert!(files.read("other.csv").is_err());
/// ```
#[derive(Debug, Clone, Default)]
pub struct InMemory(pub BTreeMap<String, Vec<u8>>);

impl<const N: usize> From<[(String, Vec<u8>); N]> for InMemory {
    fn from(files: [(String, Vec<u8>); N]) -> InMemory {
        InMemory(files.into_iter().collect())
    }
}

impl DataFiles for InMemory {
    fn read(&self, name: &str) -> Result<String, String> {
        match self.0.get(name) {
            Some(bytes) if bytes.len() as u64 > MAX_DATA_FILE_BYTES => {
                Err("larger than 64 MiB".into())
            }
            Some(bytes) => Ok(String::from_utf8_lossy(bytes).into_owned()),
            None => Err("not among the files given".into()),
        }
    }
}
