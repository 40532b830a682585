"""The EOSMA paper's study settings in one place (Yin et al. 2022, Sci. Rep. 12:9421): Table 3's
budgets of scenarios 1 and 2, the success rule, and the multi-objective study's budget. The
optimizers' presets, the paper's IK rule and the built-in study specs all read them here."""

# Table 3: scenario 1 (position only) N = 50, max_t = 500; scenario 2 (pose) N = 100, 1000
TABLE3 = {"position": (50, 500), "pose": (100, 1000)}
PRESETS = {"position": "scenario1", "pose": "scenario2"}  # the presets named after them
SCENARIO_TARGETS = 100  # random targets per scenario, one run each

# the success rule: a run succeeds below this fitness; otherwise solve again until this many
# runs have failed
SUCCESS_THRESHOLD = 1e-6
MAX_FAILURES = 10
# Eq. 31's weight w of the joint displacement from q_ref, as in the paper's simulation (θ1 →
# P2-sim): what a paper method adds to a q_ref (eosma.ik.methods, the command line)
Q_REF_PENALTY = 1e-15

# the multi-objective study (Table 8): N = 100, 1000 iterations, archive 100, 20 runs
MO_BUDGET = (100, 1000)
MO_ARCHIVE = 100
MO_RUNS = 20
