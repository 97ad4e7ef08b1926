//! `thrust mc --shard I/N` and `thrust mc-merge`: the merged shards are the one-machine run,
//! byte for byte; shards of different runs, missing or doubled shards are refused.

use crate::util::{Sandbox, repo};

/// Runs `mc` on `rocket` for every shard of `shards`, each written to its file.
fn shard_files(
    sandbox: &Sandbox,
    tag: &str,
    rocket: &str,
    extra: &[&str],
    shards: usize,
) -> Vec<String> {
    (1..=shards)
        .map(|i| {
            let mut args = vec!["mc", rocket];
            args.extend_from_slice(extra);
            let shard = format!("{i}/{shards}");
            args.extend(["--shard", &shard]);
            let run = sandbox.run(&args);
            assert_eq!(run.code, Some(0), "{}", run.stderr);
            let path = sandbox.write(&format!("{tag}-shard{i}.json"), &run.stdout);
            path.to_str().unwrap().to_string()
        })
        .collect()
}

#[test]
fn merged_shards_equal_the_whole_run_byte_for_byte() {
    let sandbox = Sandbox::new();
    for (rocket, samples, shards) in [
        ("examples/alpha_a8_dispersion.toml", "1001", 3),
        // A staged rocket: each dropped stage's landing travels in the shards too.
        ("examples/two_stage_c6.toml", "300", 2),
    ] {
        let rocket = repo(rocket);
        let flags = ["--samples", samples, "--seed", "11"];
        let files = shard_files(&sandbox, samples, &rocket, &flags, shards);
        for format in ["json", "text"] {
            let mut whole_args = vec!["mc", rocket.as_str(), "--format", format];
            whole_args.extend_from_slice(&flags);
            let whole = sandbox.run(&whole_args);
            assert_eq!(whole.code, Some(0), "{}", whole.stderr);
            // In any order.
            let mut merge_args = vec!["mc-merge", "--format", format];
            merge_args.extend(files.iter().rev().map(String::as_str));
            let merged = sandbox.run(&merge_args);
            assert_eq!(merged.code, Some(0), "{}", merged.stderr);
            assert_eq!(merged.stdout, whole.stdout, "{rocket} {format}");
        }
    }
}

#[test]
fn shards_that_do_not_make_one_run_are_refused() {
    let sandbox = Sandbox::new();
    let rocket = repo("examples/alpha_a8_dispersion.toml");
    let files = shard_files(&sandbox, "run", &rocket, &["--samples", "60"], 3);
    let other_seed = shard_files(
        &sandbox,
        "seed2",
        &rocket,
        &["--samples", "60", "--seed", "2"],
        3,
    );
    let refused = |args: &[&str], message: &str| {
        let mut all = vec!["mc-merge"];
        all.extend_from_slice(args);
        let run = sandbox.run(&all);
        assert_eq!(run.code, Some(1), "{args:?}");
        assert!(run.stderr.contains(message), "{args:?}: {}", run.stderr);
    };
    refused(&[&files[0], &files[2]], "shard 2 of 3 is missing");
    refused(&[&files[0], &files[1]], "shard 3 of 3 is missing");
    refused(
        &[&files[0], &files[0], &files[1], &files[2]],
        "shard 1 of 3 is given twice",
    );
    refused(
        &[&files[0], &other_seed[1], &files[2]],
        "belongs to another run than shard 1 (the seed differs)",
    );
    let not_a_shard = sandbox.write("notes.json", "{\"apogee_m\": 3}");
    refused(&[not_a_shard.to_str().unwrap()], "not a thrust mc shard");
    // The rocket edited after the shards flew.
    let copy = sandbox.write("rocket.toml", &std::fs::read_to_string(&rocket).unwrap());
    let copies = shard_files(
        &sandbox,
        "copy",
        copy.to_str().unwrap(),
        &["--samples", "40"],
        2,
    );
    std::fs::write(
        &copy,
        std::fs::read_to_string(&rocket).unwrap() + "\n# edited\n",
    )
    .unwrap();
    refused(
        &[&copies[0], &copies[1]],
        "the rocket file changed since the shards were flown",
    );
}

#[test]
fn a_shard_takes_neither_a_confidence_target_nor_a_plot() {
    let sandbox = Sandbox::new();
    let rocket = repo("examples/alpha_a8_dispersion.toml");
    for (extra, message) in [
        (["--until-ci", "0.5"], "--shard excludes --until-ci"),
        (
            ["--plot", "mc.svg"],
            "make the plot and the maps with thrust mc-merge",
        ),
    ] {
        let mut args = vec!["mc", rocket.as_str(), "--shard", "1/2"];
        args.extend_from_slice(&extra);
        let run = sandbox.run(&args);
        assert_eq!(run.code, Some(1));
        assert!(run.stderr.contains(message), "{}", run.stderr);
    }
    let run = sandbox.run(&["mc", rocket.as_str(), "--shard", "3/2"]);
    assert_eq!(run.code, Some(2));
    assert!(
        run.stderr.contains("give the shard as I/N with 1 ≤ I ≤ N"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_shard_claiming_an_impossible_run_is_refused_without_allocating_it() {
    let sandbox = Sandbox::new();
    let rocket = repo("examples/alpha_a8_dispersion.toml");
    let files = shard_files(&sandbox, "big", &rocket, &["--samples", "20"], 1);
    let text = std::fs::read_to_string(&files[0]).unwrap();
    let forged = text.replacen("\"samples\":20", "\"samples\":18446744073709551615", 1);
    assert_ne!(forged, text);
    let file = sandbox.write("forged.json", &forged);
    let run = sandbox.run(&["mc-merge", file.to_str().unwrap()]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(run.stderr.contains("is not one mc makes"), "{}", run.stderr);
}
