# A run-to-failure series under a load schedule (docs/datasets.md §6): the dataset preset's
# bearing 1 with an outer-race spall at the load-zone centre, initiating after 1 h and growing
# by a Paris law on its over-rolling cycles, dw/dN = C (w/w0)^(m/2) (F/F_ref)^(m/3) (m = 3, the
# long-crack exponent of bearing steels; C chosen for a life of about 11 h), while the radial
# load steps from 100 N to 150 N at 4 h and to 200 N at 7 h (an accelerated test's load
# steps): the heavier the load the faster the growth, and a Paris law's late rise. A 0.5 s
# snapshot every 20 min at 1800 rpm, 25.6 kHz.
#   rotor-rig sweep sweeps/run_to_failure_outer_race.yaml --out data/run_to_failure_outer_race
#   python examples/health_indicators.py data/run_to_failure_outer_race
base: ../config/dataset.yaml
settle: 0.3
duration: 0.5
set:
  damage.bearing: 1
  damage.location: outer_race
  damage.depth: 0.1e-3
  damage.phase_deg: 0.0         # deg from the load-zone centre
  damage.growth.law: paris
  damage.growth.onset: 3600.0
  damage.growth.initial_width: 0.1e-3
  damage.growth.paris_coefficient: 3.0e-11   # m per over-rolling cycle at 0.1 mm under 100 N at the bearing
  damage.growth.paris_exponent: 3.0
  damage.growth.reference_load: 100.0        # N, the bearing's radial load
series:
  interval: 1200.0
  life: 43200.0                 # s (12 h: the series ends at failure before)
  failure_width: 2.0e-3
  seed: 101
  schedule:
    - {time: 0.0, speed_rpm: 1800, radial_load: 100.0}
    - {time: 14400.0, radial_load: 150.0}
    - {time: 25200.0, radial_load: 200.0}
export:
  format: hdf5
  sample_rate: 25600
