"""Fly the examples/ rockets in RocketPy and in `thrust sim`; print a Markdown comparison.

Both sides get the same inputs: the motor file's curve with linear interpolation and
propellant mass falling with impulse (RocketPy's PointMassMotor assumes a constant exhaust
velocity, as `thrust` does), constant C_D, the standard atmosphere (RocketPy: ISO 2533, equal
to US 1976 below 32 km), no wind, a vertical rail and constant gravity 9.80665 m/s².
"""

import csv
import json
import math
import subprocess
import sys
import time
import tomllib
from pathlib import Path

from rocketpy import Environment, Flight, PointMassMotor, PointMassRocket, Rocket, SolidMotor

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


def criterion_seconds(bench):
    """The middle estimate of one criterion benchmark of crates/design/benches/flight_models.rs, s."""
    out = subprocess.run(["cargo", "bench", "--quiet", "-p", "thrust-design", "--bench", "flight_models", "--", bench],
                         check=True, capture_output=True, text=True, cwd=ROOT).stdout
    line = next(l for l in out.splitlines() if "time:" in l)
    value, unit = line.split("[")[1].split()[2:4]
    return float(value) * {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}[unit]


def row(name, ours, theirs, unit):
    difference = 100.0 * (ours - theirs) / theirs if theirs else float("nan")
    return f"| {name} | {ours:.3f} {unit} | {theirs:.3f} {unit} | {difference:+.3f} % |"


def calisto_rocketpy():
    """RocketPy's getting-started Calisto in its 6-DOF model, with the inputs of
    examples/calisto/calisto.toml: its published motor, mass, inertia and parts (fins without an
    airfoil file, so both sides use the flat-plate fin lift), the drag table both sides read,
    a rail at 84°, the standard atmosphere, no wind and constant gravity; RocketPy's default
    tolerances (rtol 1e-6), as calisto.toml sets for thrust."""
    folder = ROOT / "examples" / "calisto"
    table = [line.split(",") for line in (folder / "calisto_drag.csv").read_text().splitlines()[1:]]
    drag = {}
    for column, name in [(1, "off"), (2, "on")]:
        path = ROOT / "target" / f"peer-calisto-drag-{name}.csv"
        path.write_text("".join(f"{row[0]},{row[column]}\n" for row in table))
        drag[name] = str(path)
    motor = SolidMotor(
        thrust_source=str(folder / "Cesaroni_M1670.eng"), dry_mass=1.815, dry_inertia=(0.125, 0.125, 0.002),
        nozzle_radius=33 / 1000, grain_number=5, grain_density=1815, grain_outer_radius=33 / 1000,
        grain_initial_inner_radius=15 / 1000, grain_initial_height=120 / 1000, grain_separation=5 / 1000,
        grains_center_of_mass_position=0.397, center_of_dry_mass_position=0.317, nozzle_position=0,
        burn_time=3.9, throat_radius=11 / 1000, coordinate_system_orientation="nozzle_to_combustion_chamber")
    rocket = Rocket(radius=127 / 2000, mass=14.426, inertia=(6.321, 6.321, 0.034), power_off_drag=drag["off"],
                    power_on_drag=drag["on"], center_of_mass_without_motor=0,
                    coordinate_system_orientation="tail_to_nose")
    rocket.set_rail_buttons(upper_button_position=0.0818, lower_button_position=-0.6182, angular_position=45)
    rocket.add_motor(motor, position=-1.255)
    rocket.add_nose(length=0.55829, kind="vonKarman", position=1.278)
    rocket.add_trapezoidal_fins(n=4, root_chord=0.120, tip_chord=0.060, span=0.110, position=-1.04956,
                                cant_angle=0.5)
    rocket.add_tail(top_radius=0.0635, bottom_radius=0.0435, length=0.060, position=-1.194656)
    env = Environment(gravity=G0, elevation=1400)
    env.set_atmospheric_model(type="standard_atmosphere")
    started = time.perf_counter()
    flight = Flight(rocket=rocket, environment=env, rail_length=5.2, inclination=84, heading=0,
                    terminate_on_apogee=True)
    elapsed = time.perf_counter() - started
    return rocket, flight, elapsed


def calisto(binary):
    """Calisto in both; RocketPy's numbers are also written to examples/calisto/rocketpy.json,
    which the test suite compares `thrust sim` with."""
    rocket_file = ROOT / "examples" / "calisto" / "calisto.toml"
    run = lambda *args: json.loads(subprocess.run([binary, *args, "--format", "json"], check=True,
                                                  capture_output=True, text=True).stdout)
    ours = run("sim", str(rocket_file))
    aero = run("aero", str(rocket_file), "--mach", "0")
    rocket, flight, elapsed = calisto_rocketpy()
    theirs = {
        "source": "scripts/peer-rocketpy.sh: RocketPy 1.13.0, 6 DOF, its default tolerances (rtol 1e-6), inputs of calisto.toml",
        "apogee_m": flight.apogee - flight.env.elevation,
        "apogee_time_s": flight.apogee_time,
        "max_speed_mps": max(abs(v) for v in flight.speed.y_array),
        "rail_exit_speed_mps": flight.out_of_rail_velocity,
        "apogee_north_m": flight.y(flight.apogee_time),
        "apogee_east_m": flight.x(flight.apogee_time),
        "static_margin_liftoff_cal": rocket.static_margin(0),
        "run_time_s": elapsed,
    }
    (rocket_file.parent / "rocketpy.json").write_text(json.dumps(theirs, indent=2) + "\n")
    for key, label, unit in [("apogee_m", "apogee", "m"), ("apogee_time_s", "apogee time", "s"),
                             ("max_speed_mps", "max speed", "m/s"), ("rail_exit_speed_mps", "rail exit speed", "m/s"),
                             ("apogee_north_m", "apogee north of the pad", "m")]:
        print(row(f"Calisto {label}", ours[key], theirs[key], unit))
    print(f"| Calisto apogee east of the pad (RocketPy adds the Coriolis acceleration, at latitude 0) | {ours['apogee_east_m']:.3f} m | "
          f"{theirs['apogee_east_m']:.3f} m | |")
    margin = theirs["static_margin_liftoff_cal"]
    print(f"| Calisto static margin at lift-off (Mach 0) | {aero['static_margin_cal']:.3f} cal | {margin:.3f} cal "
          f"| {aero['static_margin_cal'] - margin:+.3f} cal |")
    return elapsed


FLIGHTS = [("bella-lui-2020", "bella-lui", 458.97), ("cavour-2023", "cavour", 2789.0),
           ("ndrt-2020", "ndrt", 1316.74), ("valetudo-2019", "valetudo", 860.0)]


def two_columns(path):
    """A drag table as RocketPy reads it: Mach and C_D, no header."""
    rows = [r for r in csv.reader(path.read_text().splitlines()) if r]
    if rows and not rows[0][0].replace(".", "", 1).strip().isdigit():
        rows = rows[1:]
    # Repeated Mach numbers averaged, as `thrust` reads them (RocketPy's interpolation divides
    # by their zero spacing).
    by_mach = {}
    for r in rows:
        by_mach.setdefault(float(r[0]), []).append(float(r[1]))
    out = ROOT / "target" / f"peer-{path.parent.name}-{path.stem}.csv"
    out.write_text("".join(f"{m},{sum(c) / len(c)}\n" for m, c in sorted(by_mach.items())))
    return str(out)


def curve_points(path):
    """A .eng file's (time, thrust) points, with (0, 0) put first only when the curve starts
    later, as `thrust` reads it (RocketPy's .eng reader always puts it first, which repeats
    t = 0 for a curve that starts there)."""
    lines = [l.split(";")[0].split() for l in path.read_text(encoding="latin-1").splitlines()]
    rows = [l for l in lines if l][1:]
    points = [(float(t), float(f)) for t, f in rows]
    return ([(0.0, 0.0)] if points[0][0] > 0 else []) + points


def us1976(height_m):
    """US 1976 troposphere: temperature, K, and pressure, Pa."""
    temperature = 288.15 - 0.0065 * height_m
    return temperature, 101325.0 * (temperature / 288.15) ** 5.25588


def sounding_environment(env, path, site_m):
    """The ERA5 profile as RocketPy's custom atmosphere, with a level at the pad continued
    from the lowest one in the US 1976 shape (as `thrust` continues a sounding)."""
    rows = sorted((float(r["height_m_ASL"]), float(r["pressure_hPa"]) * 100.0, float(r["temperature_K"]),
                   float(r["wind_u_east_m_s"]), float(r["wind_v_north_m_s"]))
                  for r in csv.DictReader(path.read_text().splitlines()))
    h0, p0, t0, u0, v0 = rows[0]
    if site_m < h0:
        (ts, ps), (tl, pl) = us1976(site_m), us1976(h0)
        rows.insert(0, (site_m, p0 * ps / pl, t0 + ts - tl, u0, v0))
    env.set_atmospheric_model(type="custom_atmosphere", pressure=[(r[0], r[1]) for r in rows],
                              temperature=[(r[0], r[2]) for r in rows], wind_u=[(r[0], r[3]) for r in rows],
                              wind_v=[(r[0], r[4]) for r in rows])


def real_flight_rocketpy(folder, name):
    """Replays the RocketPy calls of ../shared/flights/*/spec.json "airframe" (motor, rocket,
    buttons, nose, fins, tail), with the motor file, drag, launch and weather of the
    examples/flights/*-6dof.toml file that `thrust` flies."""
    ours = tomllib.loads((folder / f"{name}-6dof.toml").read_text())
    spec = json.loads((ROOT.parent / "shared" / "flights" / folder.name / "spec.json").read_text())
    motor = rocket = None
    for call in spec["airframe"]["rocketpy"]["calls"]:
        args = {k: (tuple(v.get("value")) if isinstance(v.get("value"), list) else v.get("value"))
                for k, v in call["args"].items()}
        if call["call"] == "SolidMotor":
            args["thrust_source"] = curve_points(folder / ours["motor"]["file"])
            motor = SolidMotor(**args)
        elif call["call"] == "Rocket":
            drag = ours["rocket"]
            if "cd" in drag:
                args["power_off_drag"] = args["power_on_drag"] = drag["cd"]
            else:
                args["power_off_drag"] = two_columns(folder / drag["cd_mach_file"])
                args["power_on_drag"] = two_columns(folder / drag.get("cd_mach_power_on_file", drag["cd_mach_file"]))
            rocket = Rocket(**args)
        elif call["call"] == "add_motor":
            rocket.add_motor(motor, position=args["position"])
        else:
            getattr(rocket, call["call"])(**args)
    launch = ours["launch"]
    env = Environment(gravity=G0, elevation=launch["site_altitude_m"])
    sounding = ours.get("environment", {}).get("sounding")
    if sounding:
        sounding_environment(env, folder / sounding, launch["site_altitude_m"])
    else:
        env.set_atmospheric_model(type="standard_atmosphere")
    started = time.perf_counter()
    flight = Flight(rocket=rocket, environment=env, rail_length=launch["rail_length_m"],
                    inclination=launch["elevation_deg"], heading=launch["heading_deg"], terminate_on_apogee=True)
    return flight, time.perf_counter() - started


def real_flights(binary):
    print()
    print("| flight (6-DOF, airframe and the team's drag) | measured apogee | thrust sim | RocketPy 1.13 | thrust's error | RocketPy's error | RocketPy run time |")
    print("|---|---|---|---|---|---|---|")
    errors = {"thrust": [], "rocketpy": []}
    for directory, name, measured in FLIGHTS:
        folder = ROOT / "examples" / "flights" / directory
        ours = json.loads(subprocess.run([binary, "sim", str(folder / f"{name}-6dof.toml"), "--format", "json"],
                                         check=True, capture_output=True, text=True).stdout)
        flight, elapsed = real_flight_rocketpy(folder, name)
        theirs = flight.apogee - flight.env.elevation
        ours_error, their_error = (100 * (x - measured) / measured for x in (ours["apogee_m"], theirs))
        errors["thrust"].append(abs(ours_error))
        errors["rocketpy"].append(abs(their_error))
        print(f"| {directory} | {measured:.1f} m | {ours['apogee_m']:.1f} m | {theirs:.1f} m | {ours_error:+.2f} % "
              f"| {their_error:+.2f} % | {elapsed * 1e3:.0f} ms |")
    mean = {k: sum(v) / len(v) for k, v in errors.items()}
    print(f"| mean absolute error | | | | {mean['thrust']:.2f} % | {mean['rocketpy']:.2f} % | |")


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
    elapsed = calisto(binary)
    ours_s = criterion_seconds("calisto to apogee, 6dof")
    print(f"| Calisto run time to apogee, 6 DOF (RocketPy: one flight; thrust: criterion) | {ours_s * 1e6:.1f} µs "
          f"| {elapsed * 1e3:.1f} ms | {elapsed / ours_s:.0f}× |")
    if (ROOT.parent / "shared" / "flights").is_dir():
        real_flights(binary)
    else:
        print("\n(../shared/flights not found: the real flights in RocketPy are skipped)")


if __name__ == "__main__":
    main()
