"""Fly the examples/ rockets in RocketPy and in `thrust sim`; print a Markdown comparison.

Both sides get the same inputs: the motor file's curve with linear interpolation and
propellant mass falling with impulse (RocketPy's PointMassMotor assumes a constant exhaust
velocity, as `thrust` does), constant C_D, the standard atmosphere (RocketPy: ISO 2533, equal
to US 1976 below 32 km), no wind, a vertical rail and constant gravity 9.80665 m/s².
"""

import json
import subprocess
import sys
import time
import tomllib
from pathlib import Path

from rocketpy import Environment, Flight, PointMassMotor, PointMassRocket

ROOT = Path(__file__).resolve().parent.parent
G0 = 9.80665


def thrust_sim(binary, rocket_file, stop):
    """`thrust sim` on a copy of the file that stops at apogee or keeps its recovery."""
    spec = rocket_file.read_text()
    extra = ROOT / "target" / f"peer-{rocket_file.stem}-{stop}.toml"
    if stop == "apogee":
        head, _, tail = spec.partition("[simulation]")
        rest = tail.split("\n[", 1)[1] if "\n[" in tail else ""
        spec = head + ("[" + rest if rest else "") + '\n[simulation]\nstop = "apogee"\nrtol = 1e-10\natol = 1e-10\n'
    extra.write_text(spec.replace('file = "', f'file = "{rocket_file.parent}/'))
    out = subprocess.run([binary, "sim", str(extra), "--format", "json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def motor_file(inputs):
    return ROOT / inputs["motor"]["source"].replace("bundled:", "motors/")


def rocketpy_flight(spec, flight_json, with_recovery):
    motor_path = motor_file(flight_json["inputs"])
    header = next(l for l in motor_path.read_text(encoding="latin-1").splitlines() if l.strip() and not l.strip().startswith(";")).split()
    propellant_kg, total_kg = float(header[4]), float(header[5])
    motor = PointMassMotor(thrust_source=str(motor_path), dry_mass=total_kg - propellant_kg, propellant_initial_mass=propellant_kg)
    cd = spec["rocket"]["cd"]
    rocket = PointMassRocket(radius=spec["rocket"]["diameter_m"] / 2, mass=spec["rocket"]["dry_mass_kg"],
                             center_of_mass_without_motor=0, power_off_drag=cd, power_on_drag=cd)
    rocket.add_motor(motor, position=0)
    if with_recovery:
        for device in spec.get("recovery", []):
            area = 3.141592653589793 * device["diameter_m"] ** 2 / 4
            trigger = "apogee" if device.get("deploy") == "apogee" else float(device["deploy_altitude_m"])
            rocket.add_parachute(device.get("name", "chute"), cd_s=device["cd"] * area, trigger=trigger, sampling_rate=100, lag=0)
    env = Environment(gravity=G0)
    started = time.perf_counter()
    flight = Flight(rocket=rocket, environment=env, rail_length=spec.get("launch", {}).get("rail_length_m", 1.0),
                    inclination=90, heading=0, terminate_on_apogee=not with_recovery, simulation_mode="3 DOF",
                    rtol=1e-10, atol=1e-10, max_time_step=0.01)
    elapsed = time.perf_counter() - started
    return flight, elapsed


def row(name, ours, theirs, unit):
    difference = 100.0 * (ours - theirs) / theirs if theirs else float("nan")
    return f"| {name} | {ours:.3f} {unit} | {theirs:.3f} {unit} | {difference:+.3f} % |"


def main():
    binary = sys.argv[1]
    print("| example, quantity | thrust sim | RocketPy 1.13 (3 DOF point mass) | difference |")
    print("|---|---|---|---|")
    for name in ["alpha_a8", "alpha_c6", "l850_dual_deploy"]:
        rocket_file = ROOT / "examples" / f"{name}.toml"
        spec = tomllib.loads(rocket_file.read_text())
        ours = thrust_sim(binary, rocket_file, "apogee")
        flight, elapsed = rocketpy_flight(spec, ours, with_recovery=False)
        max_speed = max(abs(v) for v in flight.speed.y_array)
        print(row(f"{name} apogee", ours["apogee_m"], flight.apogee - flight.env.elevation, "m"))
        print(row(f"{name} apogee time", ours["apogee_time_s"], flight.apogee_time, "s"))
        print(row(f"{name} max speed", ours["max_speed_mps"], max_speed, "m/s"))
        print(row(f"{name} rail exit speed", ours["rail_exit_speed_mps"], flight.out_of_rail_velocity, "m/s"))
        print(f"| {name} RocketPy run time (to apogee) | | {elapsed * 1e3:.1f} ms | |")
        if name == "l850_dual_deploy":
            ours_down = thrust_sim(binary, rocket_file, "landing")
            flight_down, _ = rocketpy_flight(spec, ours_down, with_recovery=True)
            print(row(f"{name} landing time", ours_down["landing_time_s"], flight_down.t_final, "s"))
            print(row(f"{name} landing speed", ours_down["landing_speed_mps"], abs(flight_down.vz(flight_down.t_final)), "m/s"))


if __name__ == "__main__":
    main()
