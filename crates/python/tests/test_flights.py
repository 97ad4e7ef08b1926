"""Flights: `simulate` gives the report of `thrust sim --format json` and the time series of
its `--csv`, for every example; `monte_carlo`, `guide` and `aero` the JSON of `mc`, `guide`
and `aero`."""

import json
import pathlib
import threading

import numpy as np
import pytest
import thrust
from conftest import ROOT, assert_same

EXAMPLES = sorted(p.relative_to(ROOT) for p in (ROOT / "examples").rglob("*.toml"))


def read_csv(path: pathlib.Path):
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(cell) if cell else np.nan for cell in line.split(",")] for line in lines[1:]]
    return header, np.array(rows, dtype=float).reshape(len(rows), len(header))


def test_there_are_examples():
    assert len(EXAMPLES) >= 20


@pytest.mark.parametrize("example", EXAMPLES, ids=str)
def test_simulate_equals_thrust_sim(example, cli, tmp_path):
    csv_path = tmp_path / "flight.csv"
    expected = json.loads(cli("sim", str(example), "--format", "json", "--csv", str(csv_path)))
    flight = thrust.simulate(example)
    assert_same(flight.report, expected)
    header, rows = read_csv(csv_path)
    assert list(flight.samples) == header
    for i, name in enumerate(header):
        assert flight.samples[name].shape == (rows.shape[0],)
        np.testing.assert_allclose(flight.samples[name], rows[:, i], rtol=1e-12, atol=0, equal_nan=True, err_msg=name)


def test_rocket_text_flies_like_its_file(cli):
    path = ROOT / "examples" / "alpha_c6.toml"
    from_text = thrust.simulate(path.read_text(), base_dir=path.parent)
    from_path = thrust.simulate(pathlib.Path("examples/alpha_c6.toml"))
    assert from_text.report["apogee_m"] == from_path.report["apogee_m"]
    assert from_text.report["apogee_m"] > 100


def test_rocket_text_resolves_data_files_against_base_dir(cli):
    # The Calisto reads its drag tables and motor curve from files beside it.
    path = ROOT / "examples" / "calisto" / "calisto.toml"
    expected = json.loads(cli("sim", "examples/calisto/calisto.toml", "--format", "json"))
    flight = thrust.simulate(path.read_text(), base_dir=path.parent)
    assert flight.report["apogee_m"] == expected["apogee_m"]
    with pytest.raises(thrust.ThrustError):
        thrust.simulate(path.read_text(), base_dir=ROOT / "motors")


def test_overrides_equal_an_edited_file(cli, tmp_path):
    text = (ROOT / "examples" / "alpha_c6.toml").read_text()
    assert text.count("\ncd = 0.75") == 1
    edited = tmp_path / "alpha_cd.toml"
    edited.write_text(text.replace("\ncd = 0.75", "\ncd = 0.9"))
    expected = json.loads(cli("sim", str(edited), "--format", "json"))
    flight = thrust.simulate("examples/alpha_c6.toml", overrides={"rocket.cd": 0.9})
    assert flight.report["apogee_m"] == expected["apogee_m"]
    nominal = thrust.simulate("examples/alpha_c6.toml").report["apogee_m"]
    assert flight.report["apogee_m"] < nominal


def test_motor_override_equals_the_motor_flag(cli):
    expected = json.loads(cli("sim", "examples/alpha_c6.toml", "--motor", "B6-4", "--format", "json"))
    flight = thrust.simulate("examples/alpha_c6.toml", motor="B6-4")
    assert_same(flight.report, expected)


def test_an_unknown_override_raises_naming_it():
    with pytest.raises(thrust.ThrustError, match=r"overrides: `rocket\.cdd` is no key") as raised:
        thrust.simulate("examples/alpha_c6.toml", overrides={"rocket.cdd": 0.5})
    assert raised.value.line is None


def test_a_bad_rocket_text_raises_with_its_line():
    text = "[rocket]\ndry_mass_kg = 0.034\ndiameter_m = -0.0248\ncd = 0.45\n[motor]\nname = \"C6-5\"\n"
    with pytest.raises(thrust.ThrustError) as raised:
        thrust.simulate(text)
    error = raised.value
    assert isinstance(error, ValueError)
    assert (error.line, error.column) == (3, 14)
    assert str(error).startswith("<text>:3:14: ")


def test_a_missing_rocket_file_raises():
    with pytest.raises(thrust.ThrustError, match="cannot read"):
        thrust.simulate("examples/none_such.toml")


def test_monte_carlo_equals_thrust_mc(cli):
    expected = json.loads(cli("mc", "examples/alpha_a8_dispersion.toml", "--samples", "2000", "--format", "json"))
    result = thrust.monte_carlo("examples/alpha_a8_dispersion.toml", 2000)
    per_sample = result.pop("per_sample")
    assert_same(result, expected)
    assert sorted(per_sample) == ["apogee_m", "landing_east_m", "landing_north_m", "landing_speed_mps", "max_speed_mps"]
    apogees = per_sample["apogee_m"]
    assert apogees.shape == (2000,)
    # The arrays hold the samples the statistics were taken of.
    assert np.mean(apogees) == pytest.approx(expected["apogee_m"]["mean"], rel=1e-12)
    assert np.max(apogees) == expected["apogee_m"]["max"]


def test_monte_carlo_is_the_same_on_any_thread_count():
    one = thrust.monte_carlo("examples/alpha_a8_dispersion.toml", 500, seed=7, threads=1)
    two = thrust.monte_carlo("examples/alpha_a8_dispersion.toml", 500, seed=7, threads=2)
    np.testing.assert_array_equal(one["per_sample"]["landing_east_m"], two["per_sample"]["landing_east_m"])


def test_monte_carlo_releases_the_gil():
    started, done = threading.Event(), threading.Event()
    result = {}

    def fly():
        started.set()
        result["run"] = thrust.monte_carlo("examples/alpha_a8_dispersion.toml", 20000, threads=1)
        done.set()

    worker = threading.Thread(target=fly)
    worker.start()
    started.wait()
    counter = 0
    while not done.is_set():
        counter += 1
    worker.join()
    assert result["run"]["samples"] == 20000
    # The run takes a few tenths of a second. Were the GIL held through it, this thread
    # could count only until the worker entered the call (less than one 5 ms switch
    # interval, under 100,000 turns of this loop) and not at all during it.
    assert counter > 1_000_000, counter


def test_monte_carlo_refuses_zero_samples():
    with pytest.raises(thrust.ThrustError, match="--samples must lie between"):
        thrust.monte_carlo("examples/alpha_a8_dispersion.toml", 0)


def test_guide_equals_thrust_guide(cli):
    expected = json.loads(cli("guide", "examples/alpha_c6.toml", "--format", "json"))
    entries = thrust.guide("examples/alpha_c6.toml")
    assert len(entries) >= 5
    assert_same(entries, expected)


def test_aero_equals_thrust_aero(cli):
    expected = json.loads(cli("aero", "examples/alpha_parts_c6.toml", "--format", "json"))
    assert_same(thrust.aero("examples/alpha_parts_c6.toml"), expected)
    with pytest.raises(thrust.ThrustError, match=r"\[\[part\]\]"):
        thrust.aero("examples/alpha_c6.toml")


@pytest.mark.parametrize("script", ["notebook.py", "readme_example.py"])
def test_the_python_examples_run(script):
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "python" / script)], cwd=ROOT, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert "apogee" in done.stdout and "landings" in done.stdout


def test_an_override_in_an_array_of_tables_equals_an_edited_file(cli, tmp_path):
    text = (ROOT / "examples" / "alpha_parts_c6.toml").read_text()
    assert text.count("count = 3") == 1
    edited = tmp_path / "alpha_four_fins.toml"
    edited.write_text(text.replace("count = 3", "count = 4"))
    expected = json.loads(cli("aero", str(edited), "--format", "json"))
    three = thrust.aero("examples/alpha_parts_c6.toml")
    assert_same(thrust.aero(text, base_dir=ROOT / "examples"), three)
    flown = thrust.simulate("examples/alpha_parts_c6.toml", overrides={"part.2.count": 4})
    edited_flight = json.loads(cli("sim", str(edited), "--format", "json"))
    assert flown.report["apogee_m"] == edited_flight["apogee_m"]
    # Four fins pull the centre of pressure aft.
    assert expected["cp_m"] > three["cp_m"]


def test_an_openrocket_design_flies_like_thrust_sim(cli):
    design = "tests/ork/A simple model rocket (format 1.0).ork"
    expected = json.loads(cli("sim", design, "--format", "json"))
    assert expected["apogee_m"] > 50
    assert_same(thrust.simulate(pathlib.Path(design)).report, expected)
