//! Any input that reads (as `.eng`, else `.rse`) is written as `.eng` and as `.rse`, and each
//! must read back to the same motors.
#![no_main]

use libfuzzer_sys::fuzz_target;
use thrust_parser::{
    Motor, SourceFormat, eng_token, motor_difference, read_eng, read_motors, read_rse, write_eng,
    write_rse,
};

fn motors(data: &[u8]) -> Option<Vec<Motor>> {
    let read = read_motors(data, SourceFormat::Eng).or_else(|_| read_motors(data, SourceFormat::Rse));
    read.ok().map(|motors| motors.into_iter().map(|m| m.value).collect())
}

fuzz_target!(|data: &[u8]| {
    let Some(motors) = motors(data) else { return };
    let eng = read_eng(&write_eng(&motors).text).expect("written .eng reads back");
    let rse = read_rse(&write_rse(&motors).text).expect("written .rse reads back");
    assert_eq!(eng.len(), motors.len());
    assert_eq!(rse.len(), motors.len());
    for ((motor, from_eng), from_rse) in motors.iter().zip(&eng).zip(&rse) {
        let mut as_eng = motor.clone();
        as_eng.designation = eng_token(&motor.designation);
        as_eng.manufacturer = eng_token(&motor.manufacturer);
        if let Some(why) = motor_difference(&as_eng, &from_eng.value, 1e-6) {
            panic!(".eng round trip: {why}");
        }
        if let Some(why) = motor_difference(motor, &from_rse.value, 1e-6) {
            panic!(".rse round trip: {why}");
        }
    }
});
