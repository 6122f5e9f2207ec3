"""Default values shared by the API, sweeps and the command line (one place for each).

Units: lengths in L, heights in h_a, times in T.
"""

#: Domain [0, DOMAIN_LENGTH] with the mirror end at x = 0 (the paper's "L = 2000").
DOMAIN_LENGTH = 2000.0
#: Apex height of the initial drop of active runs (the paper's h0max = 20).
ACTIVE_H0MAX = 20.0
#: How runs follow the front: 'auto' = the moving mesh for active films, regridding
#: for passive drops (:meth:`osmofilm.run.config.MeshSettings.resolved`).
MESH_STRATEGY = "auto"
#: Grid spacing at the contact line (units of L).  The error of fronts and speeds is
#: the band's: at 0.125 the reference spreading front is within 0.07 % of its converged
#: value from t = 1e7 to 9e7 (benchmarks/convergence/REPORT.md); 0.25 gives 0.14-0.26 %
#: and 0.5 pins fronts to the nodes.
FINE_SPACING = 0.125
#: The coarsest grid spacing at the contact line that a run or a steady solve takes from
#: a user's grid as it is (units of L).  On coarser cells the front sticks to the nodes:
#: the main job's drop on uniform grids is 0.1 L off the refined run's front at t = 1e6
#: at 0.5, 2 L at 1, and pinned where it started at 2 and 4.  Regridding refines such a
#: grid around the front first; a steady solve on it refuses.
COARSEST_FRONT_SPACING = 0.5
#: A grid laid out at a nominal spacing has cells a little wider where whole cells fill
#: its band (0.5003 L for 0.5 over the 30 L band of a 600 L domain): a spacing counts as
#: coarser than a limit only above ``FRONT_SPACING_SLACK * limit``.
FRONT_SPACING_SLACK = 1.1
#: The band layout of passive drops (growth_rate = 0), where a layout is not given:
#: 0.2's default.  A passive drop's contact line barely moves, so the finer band of
#: active films buys nothing there (the drop radius at s = 1e2, t = 1e6 is 40.45 at
#: both) and costs 1.2x in wall time (BENCHMARKS.md).
PASSIVE_FINE_SPACING = 0.25
PASSIVE_MAX_SPACING = 4.0
#: Half-width of the refined band that follows the contact line (units of L).
BAND = 30.0
#: Coarsest spacing away from the band (units of L): the far field can be coarse once
#: the band is fine (it moves fronts by < 0.04 %).
MAX_SPACING = 8.0
#: Largest ratio of neighbouring spacings outside the band (1.1 moves the arrested
#: front of s = 1e4, g = 1.3e-6 by +0.08 %, 1.05 by +0.02 %).
GROWTH = 1.05
#: Largest spacing behind the front, inside the film, on the moving mesh (units of L).
BEHIND_SPACING = 16.0
#: The main job, the package's default run (`osmofilm run` and `osmofilm.simulate()`, the
#: README's and the quickstart's): an active film on a soft substrate, the paper's Fig. 3b.
#: `Parameters()` stays the paper's Table S1, a passive film (growth_rate 0).
MAIN_JOB = {"softness": 1e4, "growth_rate": 5.3e-6}
#: Final time of the main job (units of T): its front has spread to x = 882 by then.
MAIN_JOB_T_END = 4e7
#: A run stops when its front comes this close to the far end of the domain.
STOP_DISTANCE = 50.0
#: Where `osmofilm scenario` writes unless told otherwise: an untracked folder, so that a
#: user's run never overwrites the committed data/ (maintainers pass --out data).
SCENARIO_OUT = "osmofilm-scenarios"
#: The most grid nodes a run lays out (osmofilm.run.config.check_node_count): a finer
#: spacing or a longer domain is refused before anything is allocated, with the count it
#: would give.  The main job's grid has 828 nodes and the finest of the convergence
#: study (fine spacing 1/32) 2,321; a short run on 20,000 nodes took 130 MB, so the
#: limit stands for about 1.3 GB.  Raise it here for a larger machine.
MAX_NODES = 200_000
