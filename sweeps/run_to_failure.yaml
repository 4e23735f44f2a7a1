# A run-to-failure series (docs/datasets.md §6): one bearing of the dataset preset, its inner
# race healthy for the first hour, then a spall of 0.1 mm growing exponentially in running time
# (dw/dt = λ w, the growth of spall length reported for run-to-failure tests at a constant
# condition; λ chosen so that the spall reaches the failure criterion, 2 mm, at 10 h — an
# accelerated life, as PRONOSTIA's) at 1800 rpm and 100 N; a 0.5 s snapshot every 20 min, each
# an independent run at the width of its running time, labelled with that time, the width and
# the remaining life. 30 snapshots, 25.6 kHz (PRONOSTIA's rate).
#   rotor-rig sweep sweeps/run_to_failure.yaml --out data/run_to_failure
#   python examples/health_indicators.py data/run_to_failure
base: ../config/dataset.yaml    # scenario file, relative to this file
settle: 0.3                     # s run before each snapshot's recording (not exported)
duration: 0.5                   # s recorded per snapshot
set:                            # dotted config edits: the defect site and its growth law
  damage.bearing: 1
  damage.location: inner_race
  damage.depth: 0.1e-3          # m: a spall lengthens along the race at about one depth
  damage.phase_deg: 0.0         # deg, body angle on the inner ring
  damage.growth.law: exponential
  damage.growth.onset: 3600.0   # s of running time before the spall initiates
  damage.growth.initial_width: 0.1e-3   # m at initiation
  damage.growth.rate: 9.25e-5   # 1/s: ×20 (0.1 → 2 mm) in 9 h, a doubling every 2.1 h
series:
  interval: 1200.0              # s of running time between snapshots
  life: 36000.0                 # s: the span of running time the series covers (it ends at failure)
  failure_width: 2.0e-3         # m: failure when the spall is this long (the RUL's criterion)
  seed: 1                       # snapshot k's noise seed is seed + k
  schedule:                     # the operating condition over life (each row from its time on)
    - {time: 0.0, speed_rpm: 1800, radial_load: 100.0}
export:
  format: hdf5                  # hdf5 | mat
  sample_rate: 25600            # Hz
