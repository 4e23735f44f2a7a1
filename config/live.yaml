# rotor_rig 'live' preset: the default of `ros2 run rotor_rig sim` — the paper's rig (Table 1)
# with all of its bearing physics (every ball a body with its tangential and spin dynamics and
# Kragelsky friction, the cage with its dynamics and pocket play, the inner-race spall), on the
# inextensional outer ring with bending orders 2-4 (no breathing mode, no extensional roots:
# docs/model.md §4.3), the second-order Rosenbrock-W step at h = 9.77 µs with the balls' normal damping
# weak and the ball at the spall in 4 sub-steps, accelerometers at 25.6 kHz: its fault signal
# close to the same model's converged one (against h/16: BPFI envelope line 0.91x, accelerometer
# RMS 0.96x, the line over its floor 0.46-0.52x, slip +3.3 %, drag +2.6 %;
# docs/engine.md §2.6, §6), at about 0.37x real time on one core of the 2-vCPU machine of
# 2026-12-18 (docs/engine.md §6: real time is out of this step's reach). The machine around the
# bearing is on: the dataset preset's background (shaft lines, the motor's line, structure-borne
# noise; fitted to CWRU's healthy drive end, docs/datasets.md §5) — `-p machine_background:=false`
# gives the bearing alone; `-p housing:=true` seats the rings in the housing below with the
# accelerometers on it (docs/model.md §7.2). config/paper.yaml is
# the paper's own model for the main job (rotor-rig run) and its reproduction.
# paper.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg); derived quantities
# (masses, inertias, contact radii, preload approach δ0) are computed by the loader.
base: paper.yaml

outer_ring:
  variant: inextensional        # rotating (general) | stationary | inextensional
  orders: [2, 3, 4]             # bending orders n
  breathing_mode: false         # n = 0 transverse coordinate
simulation:                     # integrator and sensor sampling
  accelerometer_rate: 25600.0   # Hz
  oversampling: 4               # integrator steps per accelerometer sample (h = 9.77 µs)
  speed_decimation: 25          # -> speeds and angles at 1024 Hz
  internals_decimation: 25      # -> internals (forces, cage centres, contact sums) at 1024 Hz
  jacobian_every: 4              # steps between refactorisations of W = I − hΓJ (weak damping without sub-steps: slip +8 %)
  impact_substeps: 4             # rosenbrock_w2: sub-steps for the balls at a defect (1: none, docs/engine.md §2.7)
  contact_normal_damping: weak   # rosenbrock_w2: strong | weak, the step's damping along each ball's contact normal (docs/engine.md §2.6)
background:                     # the machine's own vibration at each accelerometer besides the bearing (docs/model.md §7.1)
  reference_speed_rpm: 1800.0   # rpm: the levels below are at this shaft speed (the dataset preset's, fitted to CWRU's healthy drive end)
  shaft_harmonics: [0.25, 0.12, 0.05]   # m/s^2 RMS of the 1x, 2x, 3x shaft-speed lines (imbalance, misalignment; ∝ speed²)
  shaft_harmonic_phases_deg: [0.0, 60.0, 120.0]  # deg, each line's phase against the rotor's body angle
  electrical_frequency: 120.0   # Hz: the motor's electromagnetic line (twice a 60 Hz supply)
  electrical_amplitude: 0.05    # m/s^2 RMS of that line
  broadband_rms: 0.6            # m/s^2 RMS of the structure-borne noise at the reference speed (∝ speed)
  broadband_band: [200.0, 30000.0]  # Hz: its band (above the 12.8 kHz of this preset's output, the decimation's filter takes it)
  broadband_corner: 2000.0      # Hz: above it the noise falls 6 dB per octave (0: flat). The bearing alone:
                                # `ros2 run rotor_rig sim --ros-args -p machine_background:=false`
