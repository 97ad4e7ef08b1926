//! Where the tests find real motor files.
//!
//! The sample under `tests/corpus-sample/` (300 files of the corpus chosen to cover every
//! reading rule, with their origins in its `MANIFEST.csv`) is always there. The full
//! corpus is `$THRUST_CORPUS`, else `../shared/corpus` beside the repository; the tests that
//! need it say on stderr whether they ran or were skipped.

use std::path::{Path, PathBuf};

/// The repository's root folder.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The committed corpus sample: `eng/`, `rse/`, `MANIFEST.csv`.
///
/// ```
/// assert!(thrust_testdata::sample_dir().join("eng/Estes_A8.eng").exists());
/// ```
pub fn sample_dir() -> PathBuf {
    repo_root().join("tests/corpus-sample")
}

/// The full corpus when it is there; `None` (and a line on stderr naming `test`) when not.
pub fn full_corpus(test: &str) -> Option<PathBuf> {
    let root = match std::env::var_os("THRUST_CORPUS") {
        Some(dir) => PathBuf::from(dir),
        None => repo_root().join("../shared/corpus"),
    };
    let root = std::fs::canonicalize(&root).unwrap_or(root);
    if root.join("eng").is_dir() && root.join("rse").is_dir() {
        say(&format!(
            "{test}: ran over the full corpus at {}",
            root.display()
        ));
        Some(root)
    } else {
        say(&format!(
            "{test}: skipped over the full corpus (none at {}; set THRUST_CORPUS)",
            root.display()
        ));
        None
    }
}

/// A line on the real stderr, past the test harness's capture, so that a run shows it.
fn say(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// The bytes of corpus file `name` (`eng/Estes_A8.eng`), from the committed sample.
///
/// # Panics
/// When the sample does not hold it: a test that names a file needs it committed.
pub fn sample_file(name: &str) -> Vec<u8> {
    let path = sample_dir().join(name);
    match std::fs::read(&path) {
        Ok(bytes) => bytes,
        Err(error) => panic!("{}: {error}", path.display()),
    }
}

/// Every `.eng` and `.rse` file under `root` as (`eng/NAME`, path), sorted.
///
/// # Panics
/// When `root` has no `eng/` or `rse/` folder.
pub fn motor_files(root: &Path) -> Vec<(String, PathBuf)> {
    let mut files = Vec::new();
    for folder in ["eng", "rse"] {
        let entries = match std::fs::read_dir(root.join(folder)) {
            Ok(entries) => entries,
            Err(error) => panic!("{}: {error}", root.join(folder).display()),
        };
        for path in entries.filter_map(Result::ok).map(|e| e.path()) {
            let file = path.file_name().map(|n| n.to_string_lossy().into_owned());
            if let Some(file) = file {
                files.push((format!("{folder}/{file}"), path));
            }
        }
    }
    files.sort();
    files
}

/// Every motor that reads from the files under `root`, with its file's name (entries that do
/// not read are left out).
pub fn motors_in(root: &Path) -> Vec<(String, thrust_parser::Motor)> {
    let mut motors = Vec::new();
    for (name, path) in motor_files(root) {
        let (Some(format), Ok(bytes)) = (
            thrust_parser::SourceFormat::from_path(&name),
            std::fs::read(&path),
        ) else {
            continue;
        };
        let Ok(entries) = thrust_parser::read_motor_entries(&bytes, format) else {
            continue;
        };
        motors.extend(
            entries
                .into_iter()
                .flatten()
                .map(|m| (name.clone(), m.value)),
        );
    }
    motors
}
