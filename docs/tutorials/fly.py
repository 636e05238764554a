"""# Flying the steering law

A minimum-time transfer (Quarta & Mengali 2016) commands a sail attitude that changes over
months; a real spinning E-sail (Bassetto, Mengali & Quarta 2019) turns its spin axis only with the
torque its voltage modulation can make. Here ATT's sail 3 flies MT's Earth-Mars transfer with at
most 5% modulation, and we see what the coast costs. The same run from the command line is
`esail fly examples/fly.toml`; the [guide](../../fly.md) has the model and the answer for every sail."""

# %%
from esail.attitude import from_case
from esail.attitude.averaged import with_tether_inertia
from esail.attitude.steering import SteeringLaw
from esail.constants import AU, DAY, DEG, MM_S2
from esail.fly import FlightOptions, FlightStatus, fly_transfer
from esail.transfer import min_time_transfer

tr = min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2)     # refined model: thrust, coast, thrust
print(tr.tof / DAY, [(a / DAY, b / DAY) for a, b in tr.coast_arcs])

# %% [markdown]
# ATT's Table 1 sails have a hub of I_t = 1000 kg m^2: far too little inertia for the spin
# averaging, and the flight refuses them. Their tethers carry the real inertia:

# %%
sail = with_tether_inertia(from_case("att-sail-3"))
print(sail.I_t, sail.I_z)        # kg m^2

# %% [markdown]
# Fly it: the orbit under the thrust of the actual spin axis, the axis under the steering law,
# the voltage off on the coast (the axis then keeps its inertial direction), the spin held by an
# ideal actuator (left free, it runs away: see the guide).

# %%
fl = fly_transfer(tr, sail, SteeringLaw(m_max=0.05), FlightOptions(spin="held", rtol=1e-9, num=401))
print(fl.status.name, fl.message)
print(f"needs m = {fl.modulation_needed:.4f}; after the coast the axis is {fl.switch_errors[0] / DEG:.1f} deg "
      f"off and needs {fl.recovery_times[0] / DAY:.1f} days to recover")
assert fl.status == FlightStatus.OK and fl.switch_errors[0] > 45 * DEG

# %% [markdown]
# The flight-time penalty and the arrival miss against the ideal law:

# %%
print(fl.tof_penalty / DAY, fl.miss_position / 1e3, fl.miss_velocity)     # days, km, m/s

# %% [markdown]
# A bound below what the law needs is a result, not an error: the flight says it is not flyable
# and where. The figures are drawn from the result:

# %%
import matplotlib

matplotlib.use("Agg")
from esail.plotting.fly import plot_modulation, plot_pointing_error

tight = fly_transfer(tr, sail, SteeringLaw(m_max=0.015), FlightOptions(spin="held", rtol=1e-9, num=401))
print(tight.status.name, tight.message)
plot_pointing_error(fl)
plot_modulation(tight)

# %% [markdown]
# `esail sweep` sweeps the target `fly` over the sail design (N, L_km, omega_rph, V_kv) and the
# bound m_max. For example, sail 1 over three bounds:
#
# ```toml
# analysis = "sweep"
# target = "fly"
# [fixed]
# N = 500
# L_km = 2.0
# omega_rph = 43.46
# [grid]
# m_max = [0.005, 0.01, 0.05]
# ```
#
# `esail fly --guidance resolve` closes the loop on the trajectory: it re-solves the remaining
# minimum-time transfer from the flown state at intervals (`--guidance replan` reshapes the
# schedule instead). An `[arrival]` orbit in the scenario flies a 3-D transfer.
