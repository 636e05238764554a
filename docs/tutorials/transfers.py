"""# Minimum-time transfers

The fastest circle-to-circle transfer of an E-sail (Quarta & Mengali 2016, Sec. 5), solved by
the indirect method without a user guess, and the approximation of Eq. (49)."""

# %%
from esail.constants import AU, DEG, MM_S2
from esail.transfer import min_time_transfer

res = min_time_transfer(1.0 * AU, 1.524 * AU, 1.0 * MM_S2, "refined")      # Earth-Mars
print(res.success, res.message)
print(res.tof_days, res.revolutions, res.coast_arcs)

# %% [markdown]
# How it was found, and the checks it passed:

# %%
print(res.method, res.residual, res.h_drift)

# %% [markdown]
# The classical model with a 30 deg cone limit is about 30% faster at 1 mm/s^2:

# %%
cl = min_time_transfer(1.0 * AU, 1.524 * AU, 1.0 * MM_S2, "classical", alpha_max=30 * DEG)
print(res.tof_days / cl.tof_days - 1.0)
assert 0.25 < res.tof_days / cl.tof_days - 1.0 < 0.35

# %% [markdown]
# ## A fixed final polar angle
#
# Arriving one radian later than the free solution (phasing with a target point on Mars's
# orbit) is slower, and the optimum is no longer bang-off: it has a **singular arc**, on which
# the primer stays on the thrust-off boundary and the throttle lies strictly between 0 and 1
# (from d^2 phi/dt^2 = 0). The solver finds the arc structure by direct collocation and then
# solves the extremal by multi-arc shooting; H stays 1 through the singular arc.

# %%
import math

from esail.plotting import new_axes
from esail.plotting.transfer import plot_diagnostics, plot_throttle

late = min_time_transfer(1.0 * AU, 1.524 * AU, 1.0 * MM_S2, "refined",
                         theta1=(res.theta_final + 1.0) % (2 * math.pi))
print(late.solver, late.status, round(late.tof_days, 2), late.arc_modes)
print(late.method)
print(late.residual, late.h_drift)
assert late.success and "singular" in late.arc_modes

# %%
fig, axes = new_axes(3)
plot_diagnostics(late, axes=axes[:2])
plot_throttle(late, ax=axes[2])
fig.savefig("fixed_angle.png")
