"""# Real bodies on real dates

How long from Earth to Mars, leaving on a given date? `esail.transfer.spatial.missions.body_transfer`
solves the minimum-time rendezvous (or flyby) between bodies of the JPL DE421 ephemeris (shipped
by `skyfield-data`, nothing fetched) or small bodies from Keplerian elements, with dates as ISO
strings at the edges (a bare date is UTC) and TDB seconds past J2000 inside.
`esail.transfer.spatial.window.launch_window` scans the departure date over a window, and
`esail.ccsds.write_oem` exports any trajectory as a CCSDS Orbit Ephemeris Message. The same runs
from scenario files with `esail transfer` (the examples `transfer_earth_mars_dates.toml`,
`transfer_earth_venus_dates.toml`, `transfer_asteroid.toml`, `window_earth_mars.toml`)."""

# %% [markdown]
# ## Earth to Mars, leaving 2032-03-01
#
# A rendezvous (position and velocity matched) at a_c = 1 mm/s^2, refined thrust model, leaving
# Earth with no excess speed; the arrival date is free (minimum time). The result carries the 3-D
# transfer (`transfer`, a `SpatialTransferResult` with its history), the dates and the arrival's
# difference from the target's ephemeris state.

# %%
from esail.constants import MM_S2
from esail.transfer.spatial.missions import body_transfer

mars = body_transfer("earth", "mars", "2032-03-01", 1.0 * MM_S2, "refined")
print(mars.success, mars.message)
s = mars.summary()
print(s["departure_date"], "->", s["arrival_date"], round(mars.tof_days, 1), "days")
dr, dv = mars.miss()
print(f"arrival differs from Mars's ephemeris state by {dr:.1e} m, {dv:.1e} m/s")
assert mars.success and dr < 1e3 and dv < 1e-3

# %% [markdown]
# ## The trajectory as a CCSDS OEM
#
# The history's states (heliocentric ecliptic J2000, SI) at the epochs departure + t go to an OEM
# file (ICRF, centre the Sun, TDB); `read_oem` reads it back into esail's frame. `esail transfer`
# writes the same file as `trajectory.oem`, with the attitude and throttle in `attitude.csv`.

# %%
import numpy as np

from esail.ccsds import read_oem, write_oem

h = mars.transfer.history
epochs = mars.departure_epoch + h.t
write_oem("earth_mars.oem", epochs, np.hstack([h.position, h.velocity]), object_name="ESAIL EARTH-MARS")
back = read_oem("earth_mars.oem")
print(len(back.epochs), back.time_system, np.max(np.abs(back.states[-1, :3] - h.position[-1])))

# %% [markdown]
# ## A small launch window
#
# Four departure dates from 2032-01-01 to 2032-05-01, each date starting from its neighbour's
# solution; `table()` gives the columns of `window.csv`, and `esail.plotting.window.plot_window`
# draws flight time against departure date (with `refine=True`, the default, the best date is
# refined by a 1-D search; `photon=True` adds the photon sail). Dates that do not converge stay
# in the table with their message.

# %%
from esail.plotting.window import plot_window
from esail.transfer.spatial.window import launch_window

window = launch_window("earth", "mars", "2032-01-01", "2032-05-01", 4, 1.0 * MM_S2, refine=False)
print(window.message)
for date, days, ok in zip(window.table()["departure_date"], window.table()["tof_days"], window.converged):
    print(date, round(float(days), 1) if ok else "not converged")
ax = plot_window(window)
ax.figure.savefig("window.png", dpi=80)

# %% [markdown]
# ## Dates fixed at both ends
#
# Two more questions are answered by 1-D searches over the minimum-time transfer (not run on
# this page: each solves 5-15 transfers):
#
# * the arrival date fixed and the departure free in a window:
#   `esail.transfer.spatial.arrival_date.arrival_on("earth", "mars", "2034-07-20", "2032-02-15",
#   "2032-03-31", 1.0 * MM_S2)` gives the latest departure that arrives on that date
#   (`examples/window_arrive_on_date.toml`);
# * the departure and the arrival both fixed:
#   `esail.transfer.spatial.fixed_dates.required_acceleration("earth", "mars", "2032-03-01",
#   "2034-06-01", 1.2 * MM_S2)` gives the smallest a_c whose minimum-time transfer arrives on
#   the date (about 1.13 mm/s^2 here). It also says whether the 1.2 mm/s^2 sail reaches it; a
#   larger sail flies that transfer with its voltage lowered (`examples/transfer_fixed_dates.toml`).
