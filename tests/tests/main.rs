//! One test binary for every end-to-end test of `thrust`.

// Helpers: the built binary, a sandbox with its own library, corpus paths.
mod util;

// The bad-input catalogue: exact message per file.
mod bad_inputs;
// info, lint, convert, import: exit codes, JSON, no overwrite.
mod cli;
// curve: sampled models, mass, fit report, plot.
// compare and motors: every format.
mod compare;
mod curve;
// sim and chute: the flight contract, CSV, bad rocket files.
mod sim;
// guide and mc: the guide against single runs, Monte Carlo reproducibility.
mod landing;
mod shards;
mod sweeps;
// drag files, soundings, flight logs.
mod flights;
// golden outputs kept under tests/golden, numbers to 1e-9.
mod golden;
mod openrocket;
// OpenRocket designs: load, fly beside the stored results, convert, hostile files.
mod ork;
// what a person sees: plots parsed back.
mod plots;
// thrust serve: the HTTP API and the page.
mod serve;
// the catalogue of dangerous and sound flights, each with its findings.
mod dangerous_flights;
