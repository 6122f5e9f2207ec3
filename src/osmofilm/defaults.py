"""Default values shared by the API, sweeps and the command line (one place for each).

Units: lengths in L, heights in h_a, times in T.
"""

#: Domain [0, DOMAIN_LENGTH] with the mirror end at x = 0 (the paper's "L = 2000").
DOMAIN_LENGTH = 2000.0
#: Apex height of the initial drop of active runs (the paper's h0max = 20).
ACTIVE_H0MAX = 20.0
#: Grid spacing at the contact line (sub-percent arrest positions need 0.25).
FINE_SPACING = 0.25
#: Half-width of the refined band that follows the contact line (units of L).
BAND = 30.0
#: Coarsest spacing away from the band (units of L).
MAX_SPACING = 4.0
#: Largest ratio of neighbouring spacings outside the band.
GROWTH = 1.05
#: The README's main job (`osmofilm run`): an active film on a soft substrate (Fig. 3b).
MAIN_JOB = {"softness": 1e4, "growth_rate": 5.3e-6}
MAIN_JOB_T_END = 4e7
#: A run stops when its front comes this close to the far end of the domain.
STOP_DISTANCE = 50.0
#: Where `osmofilm scenario` writes unless told otherwise: an untracked folder, so that a
#: user's run never overwrites the committed data/ (maintainers pass --out data).
SCENARIO_OUT = "osmofilm-scenarios"
