# Faults of real sizes against the machine's background, for a detector's learning curve: inner
# race, outer race and ball defects 0.18 to 1 mm wide (CWRU's seeded faults start at 0.18 mm) at
# four background levels (1, 3, 10, 30 × the dataset preset's: docs/model.md §7), with their
# healthy runs, each three times (seeds 1-3: the sensor's and the machine's noise drawn anew);
# 1800 rpm, 50 N, 1 s recorded per run after 0.3 s of settling (156 runs; docs/datasets.md §5).
#   rotor-rig sweep sweeps/severity.yaml --out data/severity
#   python examples/envelope_classifier.py data/severity --curve
base: ../config/dataset.yaml    # scenario file, relative to this file
settle: 0.3                     # s run before the recording starts (not exported)
duration: 1.0                   # s recorded per run
profile: constant
set:
  damage.bearing: 1
grid:
  fault: [healthy, inner_race, outer_race, ball]
  fault_width: [0.18e-3, 0.36e-3, 0.53e-3, 1.0e-3]   # m, defect width (a healthy run has none: run once)
  fault_depth: [0.1e-3]         # m
  fault_angle_deg: [0.0]
  speed_rpm: [1800]
  radial_load: [50.0]           # N
  background_scale: [1.0, 3.0, 10.0, 30.0]
  seed: [1, 2, 3]
export:
  format: hdf5
  sample_rate: native
