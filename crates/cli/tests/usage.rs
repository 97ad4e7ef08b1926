//! The binary's own usage contract (the end-to-end suite lives in the `thrust-tests` crate).

use std::process::Command;

#[test]
fn usage_errors_exit_2_and_help_exits_0() {
    let thrust = env!("CARGO_BIN_EXE_thrust");
    let status = Command::new(thrust).arg("info").output().unwrap().status;
    assert_eq!(status.code(), Some(2));
    let status = Command::new(thrust)
        .args(["convert", "x.eng", "--to", "pdf"])
        .output()
        .unwrap()
        .status;
    assert_eq!(status.code(), Some(2));
    let help = Command::new(thrust).arg("--help").output().unwrap();
    assert_eq!(help.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&help.stdout).contains("import"));
}
