//! Documented limits that keep every reader linear in time and bounded in memory.
//!
//! Real files are far inside them: the longest `.eng` line in 3,277 corpus files is under
//! 200 characters, the longest curve has 274 points, the largest file 889 motors.

/// Longest accepted file, bytes (64 MiB).
pub const MAX_FILE_BYTES: usize = 64 * 1024 * 1024;
/// Longest accepted line of a `.eng` or CSV file, characters.
pub const MAX_LINE_CHARS: usize = 4096;
/// Longest designation or manufacturer, in characters (two of them and the numbers of a
/// header stay well inside a `.eng` line).
pub const MAX_NAME_CHARS: usize = 256;
/// Most curve points accepted for one motor.
pub const MAX_POINTS_PER_MOTOR: usize = 100_000;
/// Most motors accepted in one file.
pub const MAX_MOTORS_PER_FILE: usize = 10_000;
/// Deepest accepted XML element nesting in a `.rse` file (real files use 5).
pub const MAX_XML_DEPTH: usize = 16;
/// Most attributes on one XML element (real `<engine>` tags have about 30).
pub const MAX_XML_ATTRIBUTES: usize = 256;
/// Largest plausible motor mass, kg (the largest solid motors ever flown are near 700 t).
pub const MAX_MOTOR_MASS_KG: f64 = 1.0e6;
/// Largest plausible motor dimension, mm (a 100 m casing).
pub const MAX_DIMENSION_MM: f64 = 1.0e5;
/// Largest plausible thrust, N (OpenRocket refuses above 1e7 N; we allow ten times that).
pub const MAX_THRUST_N: f64 = 1.0e8;
/// Longest plausible burn time, s (a day).
pub const MAX_TIME_S: f64 = 86_400.0;
