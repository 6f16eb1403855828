# lvla pipeline parameters (default profile: sized for a 2-core CPU).
# Validated by src/lvla/config.py (`lvla params check`); profiles/*.yaml are overlays on this file.
# Units: metres, seconds; STL time bounds and horizons are steps at 10 Hz.

seed: 0                      # global seed; every stage derives per-item seeds from (seed, stage, item id)

orchestration:               # how fan-out runs inside a stage; changes no result (in no stage's DVC params)
  runner: processes          # threads | processes | dask
  workers: 2
  dask_address: null         # scheduler address for runner: dask (null starts a local cluster)

tracking:                    # MLflow; changes no result
  uri: sqlite:///mlflow.db   # relative sqlite paths resolve against the project root
  experiment: lvla
  enabled: true

stl:
  signals: [x, y, z]         # signal vocabulary G of the predicates: the drone position

formulas:                    # stage `formulas`: the candidate bank Φ and the evaluation formula sets
  held_out_structures: 3     # structures reserved for the Unseen Structure split
  per_structure:
    train: 40                # bank Φ: formulas per training structure (87 x 40 = 3480)
    unseen_parameter: 2      # fresh parameters on every training structure
    unseen_structure: 20     # formulas per held-out structure
  max_horizon: 200           # largest formula length H^φ (steps); monitor episodes must cover it
  min_window: 5              # shortest temporal interval b - a + 1 (steps)
  threshold_decimals: 2
  thresholds:                # predicate thresholds c are drawn uniformly in these ranges (m)
    x: [0.5, 9.5]
    y: [0.5, 7.5]
    z: [0.2, 3.0]
  max_attempts: 50           # redraws per formula to keep every formula distinct

monitor:
  backend: vectorized        # vectorized | rtamt (the reference; orders of magnitude slower)
