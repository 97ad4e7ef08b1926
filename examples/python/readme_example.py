import thrust
flight = thrust.simulate("examples/alpha_c6.toml")
print(f"apogee {flight.report['apogee_m']:.1f} m at {flight.report['apogee_time_s']:.2f} s, {len(flight.samples['t_s'])} samples")
run = thrust.monte_carlo("examples/alpha_a8_dispersion.toml", samples=10_000)
print(f"95 % of {run['samples']} landings within {run['landing_distance_m']['p95']:.0f} m of the pad")
