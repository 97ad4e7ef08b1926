"""Motors: read, sampled and compared as `thrust info`, `curve` and `compare` give them."""

import csv
import io
import json

import numpy as np
import pytest
import thrust
from conftest import ROOT, assert_same

BUNDLED = sorted(p.relative_to(ROOT) for p in (ROOT / "motors").iterdir() if p.suffix in (".eng", ".rse"))


def test_there_are_bundled_motors():
    assert len(BUNDLED) >= 30


@pytest.mark.parametrize("path", BUNDLED, ids=str)
def test_read_motors_equals_info_json(path, cli):
    expected = json.loads(cli("info", "--format", "json", str(path)))
    motors = thrust.read_motors(path)
    assert len(motors) == len(expected)
    for motor, info in zip(motors, expected):
        assert_same(motor.info(), info)
        # Every field is an attribute; the points an (n, 2) array.
        for key, value in info.items():
            if key != "points":
                assert_same(getattr(motor, key), value, key)
        assert motor.points.shape == (len(info["points"]), 2)
        np.testing.assert_array_equal(motor.points, np.array(info["points"]))


def test_a_library_name_reads_the_bundled_motor(cli):
    [c6] = thrust.read_motors("C6-5")
    assert (c6.designation, c6.selected_delay_s) == ("C6", 5.0)
    # The statistics of the Estes C6 as the README gives them.
    assert round(c6.total_impulse_ns, 2) == 8.82
    assert c6.impulse_class == "C"


@pytest.mark.parametrize("model", ["linear", "spline", "quartic"])
def test_curve_equals_thrust_curve(model, cli):
    [motor] = thrust.read_motors("motors/Estes_C6_1.eng")
    columns = motor.curve(model=model, step=0.01)
    rows = list(csv.reader(io.StringIO(cli("curve", "motors/Estes_C6_1.eng", "--model", model, "--step", "0.01"))))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    assert list(columns) == header
    for i, name in enumerate(header):
        np.testing.assert_allclose(columns[name], values[:, i], rtol=1e-12, atol=0)


def test_curve_refuses_a_bad_degree():
    [motor] = thrust.read_motors("motors/Estes_C6_1.eng")
    with pytest.raises(thrust.ThrustError, match="degree must be 1 to 8"):
        motor.curve(model="quartic", degree=9)


def test_compare_equals_thrust_compare(cli):
    expected = json.loads(cli("compare", "--format", "json", "A8-3", "C6-5", "motors/AeroTech_G80.eng"))
    [a8] = thrust.read_motors("A8-3")
    assert_same(thrust.compare([a8, "C6-5", "motors/AeroTech_G80.eng"]), expected)


def test_a_broken_motor_file_raises_with_its_position(tmp_path):
    bad = tmp_path / "bad.eng"
    bad.write_text("C6 18 70 5 0.0108 0.0231 Estes\n0.1 ten\n")
    with pytest.raises(thrust.ThrustError) as raised:
        thrust.read_motors(bad)
    assert raised.value.line == 2
    assert raised.value.column is not None
    assert str(raised.value).startswith(f"{bad}:2:")


def test_a_missing_file_raises():
    with pytest.raises(thrust.ThrustError, match="no such file|cannot read|no motor named"):
        thrust.read_motors("motors/none_such.eng")
