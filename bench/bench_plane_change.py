"""Benchmark table of the 3-D pure plane change cold start (1 au circular -> 1 au inclined i,
node 0.3 rad, refined model): i [deg], a_c [mm/s^2], success, wall and CPU seconds, tof [d],
work, method. The default budget grows with Edelbaum's revolutions
(:func:`esail.transfer.spatial.orbit_search.plane_change_budget`); a third argument gives an
explicit ``max_work`` instead.

Usage: python bench/bench_plane_change.py 5,10,20,30,45,60,90 1,0.3,2,0.5 [max_work]
"""
import time, sys
from esail.constants import AU, DEG, MM_S2
from esail.transfer.spatial import circular_orbit, min_time_transfer_3d
incs = [float(x) for x in sys.argv[1].split(",")]; acs = [float(x) for x in sys.argv[2].split(",")]
kw = {"max_work": float(sys.argv[3])} if len(sys.argv) > 3 else {}
for a in acs:
    for i in incs:
        t, c = time.perf_counter(), time.process_time()
        res = min_time_transfer_3d(circular_orbit(AU), circular_orbit(AU, i*DEG, 0.3), a*MM_S2, **kw)
        print(f"{i:5.1f} {a:4.2f} {res.success!s:5} {time.perf_counter()-t:7.2f}s wall {time.process_time()-c:7.2f}s cpu "
              f"{res.tof_days:9.2f} d  work {res.work:9.0f}  {res.method[:60]}  {res.message[:80]}", flush=True)
