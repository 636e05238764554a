"""# Sweeps and Monte Carlo

Run a function over a grid or over random samples, locally (in-process or on an embedded
Dask cluster) or on a cluster you already run, with reproducible seeds and nothing lost."""

# %%
import math
import tempfile

import numpy as np

from esail.constants import AU, DEG, MM_S2
from esail.sweep import grid, monte_carlo, run_sweep, read_table
from esail.sweep.targets import design_point
from esail.thrust.targets import thrust_point

# %% [markdown]
# A grid: the thrust of the refined model against pitch angle at two distances. `workers=1`
# runs in this process; leave it out to use one worker process per core.

# %%
design = grid(alpha_n=np.radians([0, 20, 40, 60]), r=[1.0 * AU, 2.0 * AU])
res = run_sweep(thrust_point, design, fixed={"model": "refined", "a_c": 1.0 * MM_S2}, workers=1, progress=False)
print(res.message)
print(res.table[["alpha_n", "r", "alpha", "gamma", "success"]])

# %% [markdown]
# Monte Carlo: point i draws from the i-th child of `SeedSequence(seed)`; the sampled values are
# recorded in the table, exactly as the function received them.

# %%
def sampler(rng):
    return {"p_dyn": float(rng.lognormal(math.log(1.84e-9), 0.55))}


out = tempfile.mkdtemp()
mc = run_sweep(design_point, monte_carlo(200, sampler, seed=1),
               fixed={"N": 100, "L": 20e3, "V": 25e3, "mass": 200.0}, workers=1, out=out, progress=False)
t, meta = read_table(f"{out}/table.parquet")
print(meta["esail_version"], t["a_c"].describe())

# %% [markdown]
# Re-running the same sweep into the same directory computes only missing points:

# %%
again = run_sweep(design_point, monte_carlo(200, sampler, seed=1),
                  fixed={"N": 100, "L": 20e3, "V": 25e3, "mass": 200.0}, workers=1, out=out, progress=False)
print(again.n_resumed)
assert again.table.equals(mc.table)

# %% [markdown]
# On a cluster: start `dask scheduler` on one machine and `dask worker tcp://HEAD:8786` on each
# of the others, then pass `scheduler="tcp://HEAD:8786"` (or set `ESAIL_SCHEDULER`, or use
# `esail sweep ... --scheduler tcp://HEAD:8786`). Nothing else changes.
