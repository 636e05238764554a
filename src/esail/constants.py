"""Physical constants, each with its unit and source.

SI units throughout. A name carries its unit only when it is not SI (none here).
The values the four implemented papers use or imply, and why esail takes them, are listed in
docs/papers-notes.md ("Notes on the papers", section Constants).
"""

from __future__ import annotations

import math

# --- units as multiplicative constants (value in SI) -------------------------------------
DAY = 86_400.0                      # s, exact
YEAR = 365.25 * DAY                 # s, Julian year (IAU)
KM = 1_000.0                        # m
MM_S2 = 1.0e-3                      # m s^-2; E-sail characteristic accelerations are quoted in mm/s^2
KV = 1.0e3                          # V
NPA = 1.0e-9                        # Pa
CM3 = 1.0e-6                        # m^3, so that n [m^-3] = n_cm3 / CM3
DEG = math.pi / 180.0               # rad
HOUR = 3_600.0                      # s
RPH = 2.0 * math.pi / HOUR          # rad/s per revolution per hour (ATT Table 1 spin rates)

# --- astronomy ---------------------------------------------------------------------------
AU = 149_597_870_700.0              # m, IAU 2012 Resolution B2 (149 597 870.7 km)
GM_SUN = 1.32712440018e20           # m^3 s^-2, the value the papers use (132 712 440 018 km^3/s^2)
R_EARTH_ORBIT = AU                  # m, reference distance r_E = 1 au of every thrust model
G_SUN_1AU = GM_SUN / AU**2          # m s^-2, solar gravity at 1 au = 5.930 mm/s^2 (AEP Eq. 12)
MASS_RATIO_SUN_EARTH_MOON = 3.0404e-6  # -, m_(E+M) / (m_S + m_(E+M)), Niccolai et al. (AEP) Sec. II
ECC_EARTH_MOON_BARYCENTRE = 0.0167086  # -, eccentricity of the Earth+Moon orbit, J2000 (Simon et al. 1994)

# --- physics -----------------------------------------------------------------------------
EPS0 = 8.8541878188e-12             # F m^-1, vacuum permittivity, CODATA 2022
M_PROTON = 1.67262192595e-27        # kg, proton mass, CODATA 2022

# --- nominal solar wind at 1 au ----------------------------------------------------------
SOLAR_WIND_SPEED = 400.0e3          # m s^-1, Bassetto et al. (2019) Sec. 2.1; AEP early-warning time
SOLAR_WIND_DENSITY_1AU = 5.0e6      # m^-3 (5 cm^-3), reproduces ATT's sigma values (docs/papers-notes.md#att-density)
SOLAR_WIND_PRESSURE_1AU = 2.0e-9    # Pa (2 nPa), mean dynamic pressure at 1 au, Niccolai et al. (AEP) Sec. III-B
SOLAR_WIND_POTENTIAL = 1.0e3        # V (1 kV), V_w, Bassetto et al. (2019) Eq. (5); Janhunen (2004)
TETHER_LINEAR_DENSITY = 1.0e-5      # kg m^-1, rho, Bassetto et al. (2019) Eq. (8)
SIGMA_COEFFICIENT = 0.18            # -, the 0.18 of Bassetto et al. (2019) Eq. (5) and AEP Eq. (8)

__all__ = [name for name in dir() if name.isupper()]
