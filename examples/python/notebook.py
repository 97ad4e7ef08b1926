# %% [markdown]
# # thrust from Python
#
# A notebook-style walk through the `thrust` package (run it as a script, or cell by cell
# in Jupyter or VS Code: the `# %%` lines mark the cells). Run from the repository's root:
#
#     python examples/python/notebook.py
#
# It reads a motor, flies a rocket, plots its altitude (when matplotlib is installed) and
# runs a Monte Carlo dispersion.

# %%
import pathlib

import numpy as np
import thrust

# %% [markdown]
# ## A motor
# `read_motors` takes a file or a library name; each `Motor` has the fields of
# `thrust info --format json` as attributes and its points as an (n, 2) array.

# %%
[c6] = thrust.read_motors("C6-5")
print(f"{c6.manufacturer} {c6.designation}: class {c6.impulse_class}, {c6.total_impulse_ns:.2f} N·s, "
      f"burn {c6.burn_time_s:.2f} s, peak {c6.peak_thrust_n:.1f} N; {c6.points.shape[0]} points")
curve = c6.curve(model="spline", step=0.01)
print(f"spline model: {curve['t_s'].size} samples, impulse {np.trapezoid(curve['thrust_n'], curve['t_s']):.2f} N·s"
      if hasattr(np, "trapezoid") else f"spline model: {curve['t_s'].size} samples")

# %% [markdown]
# ## A flight
# `simulate` gives the report of `thrust sim --format json` as a dict and the time series
# as NumPy arrays named like its CSV columns. `overrides` changes a key without a file.

# %%
flight = thrust.simulate("examples/alpha_c6.toml")
draggy = thrust.simulate("examples/alpha_c6.toml", overrides={"rocket.cd": 0.9})
report = flight.report
print(f"apogee {report['apogee_m']:.1f} m at {report['apogee_time_s']:.2f} s "
      f"(C_D 0.9: {draggy.report['apogee_m']:.1f} m); max speed {report['max_speed_mps']:.1f} m/s; "
      f"lands at {report['landing_speed_mps']:.1f} m/s")
for warning in report["warnings"]:
    print(f"  {warning['severity']}: {warning['message']}")

# %%
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no plot (pip install matplotlib)")
else:
    samples = flight.samples
    figure, axis = plt.subplots(figsize=(7, 4))
    axis.plot(samples["t_s"], samples["altitude_m"], label="C_D 0.75")
    axis.plot(draggy.samples["t_s"], draggy.samples["altitude_m"], label="C_D 0.9")
    axis.set_xlabel("time (s)")
    axis.set_ylabel("altitude (m)")
    axis.set_title(report["name"])
    axis.legend()
    out = pathlib.Path("target") / "python-altitude.png"
    out.parent.mkdir(exist_ok=True)
    figure.savefig(out, dpi=100)
    print(f"altitude plot: {out}")

# %% [markdown]
# ## A Monte Carlo run
# The JSON of `thrust mc` plus `per_sample` arrays in sample order.

# %%
run = thrust.monte_carlo("examples/alpha_a8_dispersion.toml", samples=10_000, seed=1)
apogees = run["per_sample"]["apogee_m"]
east, north = run["per_sample"]["landing_east_m"], run["per_sample"]["landing_north_m"]
print(f"{run['samples']} flights: apogee {np.mean(apogees):.1f} ± {np.std(apogees):.1f} m; "
      f"mean landing {np.mean(east):.0f} m east, {np.mean(north):+.1f} m north")
for ellipse in run["landing_zone"]["ellipses"]:
    print(f"  {ellipse['probability']:.0%} ellipse: {ellipse['semi_major_m']:.0f} × {ellipse['semi_minor_m']:.0f} m, "
          f"holds {ellipse['fraction_inside']:.1%} of the landings")
