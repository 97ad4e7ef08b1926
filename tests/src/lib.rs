//! End-to-end tests of the `thrust` binary live in `tests/`.
