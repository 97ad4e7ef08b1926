//! Helpers: the built `thrust` binary, a private library folder, corpus paths.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `thrust` binary beside this test, built (or found up to date) once per run, so that
/// `cargo test -p thrust-tests` works on its own.
pub fn binary() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let exe = std::env::current_exe().unwrap();
            let dir = exe.parent().and_then(Path::parent).unwrap();
            let binary = dir.join(format!("thrust{}", std::env::consts::EXE_SUFFIX));
            // Always asked for, so that it is never stale (a no-op when it is up to date).
            {
                let release = dir.file_name().is_some_and(|n| n == "release");
                let mut build = Command::new(env!("CARGO"));
                build.args(["build", "-p", "thrust-cli", "--bin", "thrust"]);
                if release {
                    build.arg("--release");
                }
                let status = build.current_dir(repo("")).status().unwrap();
                assert!(status.success(), "cargo build -p thrust-cli failed");
            }
            assert!(binary.exists(), "{} not built", binary.display());
            binary
        })
        .clone()
}

/// A test's own working folder and user library.
pub struct Sandbox {
    pub dir: tempfile::TempDir,
}

/// What one run printed and returned.
pub struct Run {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

impl Default for Sandbox {
    fn default() -> Self {
        Self::new()
    }
}

impl Sandbox {
    pub fn new() -> Sandbox {
        Sandbox {
            dir: tempfile::tempdir().unwrap(),
        }
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    pub fn library(&self) -> PathBuf {
        self.path("library")
    }

    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.path(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    /// Runs `thrust` in the sandbox with `THRUST_LIBRARY` pointing at its library.
    pub fn run(&self, args: &[&str]) -> Run {
        let output: Output = Command::new(binary())
            .args(args)
            .current_dir(self.dir.path())
            .env("THRUST_LIBRARY", self.library())
            .output()
            .unwrap();
        Run {
            code: output.status.code(),
            stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
        }
    }

    pub fn json(&self, args: &[&str]) -> serde_json::Value {
        let run = self.run(args);
        assert_eq!(run.code, Some(0), "{args:?}: {}", run.stderr);
        serde_json::from_str(&run.stdout).unwrap()
    }
}

/// A real motor file of the committed corpus sample (`eng/Estes_A8.eng`).
pub fn corpus(name: &str) -> String {
    thrust_testdata::sample_dir()
        .join(name)
        .display()
        .to_string()
}

pub fn repo(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(name)
        .display()
        .to_string()
}

pub fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|e| {
            e.filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// The number at `field` of a JSON object (the test fails naming the field when it is not
/// one).
pub fn number(value: &serde_json::Value, field: &str) -> f64 {
    value[field]
        .as_f64()
        .unwrap_or_else(|| panic!("{field} missing in {value}"))
}
