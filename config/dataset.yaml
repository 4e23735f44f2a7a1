# rotor_rig 'dataset' preset: the fastest model that carries every fault of the catalogue — the
# paper's rig (Table 1) with dynamic balls (every ball a body: inner race, outer race and ball
# defects) in a normal-clearance bearing (CN, P_d = 10 µm, the middle of a 6202's 3-18 µm in ISO
# 5753-1; no preload: a load zone, the unloaded balls free) lubricated (the squeeze film of an ISO
# VG 100 oil across the gaps, its grade fitted: docs/model.md §3.12, §3.13; the cage's pockets spherical, their
# oil film the conforming pocket's: §3.17; a healthy run Gaussian in its resonance band at every speed and load
# of the catalogue: docs/datasets.md §5; under the rotor's weight alone the ball train breaks loose, so the
# catalogue's loads start at 50 N: docs/model.md §3.12), its balls an ISO 3290-1 G16 set (diameters
# spread 0.8 µm: docs/model.md §3.15), the inextensional outer ring with orders
# 2-4, the second-order Rosenbrock-W step at h = 7.81 µs with the balls' normal damping weak, in
# contact only (docs/engine.md §2.6: accelerometer RMS within 10 % of the same model at h/8 for
# every fault type, the resonance band's defect line 0.67-0.78x of it with the preload, 0.69-0.82x
# with the clearance and the film at 1800 rpm), accelerometers at 64 kHz with a mounted resonance at
# 25 kHz, race waviness, a balance-grade imbalance (G 6.3 at 3600 rpm), the machine's background
# vibration (shaft lines, the motor's line, structure-borne noise: docs/model.md §7.1), each outer
# ring seated in a housing with the accelerometers on the housing (§7.2), the healthy baseline of
# the sweeps (rotor-rig sweep, docs/datasets.md). Everything else as config/paper.yaml.
# paper.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg); derived quantities
# (masses, inertias, contact radii, preload approach δ0) are computed by the loader.
base: paper.yaml

rotor:
  imbalances:
    - mass: 0.005               # kg (G 6.3 at 3600 rpm: m ε ≈ 5e-5 kg m)
      radius: 0.010             # m
      phase_deg: 0.0            # deg, body angle
      position: 0.300           # m
bearing:
  ball_diameter_variation: 0.8e-6       # m, the set's diameter spread: ISO 3290-1 grade G16 (V_DwL 0.8 µm; docs/model.md §3.15)
  clearance: 10.0e-6                    # m, diametral radial clearance P_d: CN for a 6202 (ISO 5753-1: 3-18 µm)
  cage:
    pocket_shape: spherical     # flat (the paper's two flat sides) | spherical (a pressed-steel cage's pocket, radius r_b + c_p/2): the pocket's oil film (docs/model.md §3.17)
  waviness:                     # race-radius profiles r + Σ A_k cos(k φ + ψ_k) (docs/model.md §3.10)
    inner:
      orders: [5, 6]            # lobes per turn k ([] = a round race)
      amplitudes: [0.15e-6, 0.10e-6]  # m, A_k
      phases_deg: [0.0, 40.0]   # deg, ψ_k
    outer:
      orders: [3, 6]
      amplitudes: [0.20e-6, 0.10e-6]
      phases_deg: [0.0, 75.0]
contact:
  preload: 0.0                  # N, every race contact at the paper start (0: the bearing has a clearance)
  damping_model: in_contact     # paper (regardless of clearance) | in_contact (needed with a clearance)
  oil_viscosity: 0.087          # Pa s, lubricant η: ISO VG 100 at 40 °C (a bearing grease's base oil), a squeeze film across open gaps; FITTED: the grade picked after VG 32 (0.0275) left the balls rattling (docs/model.md §3.13)
outer_ring:
  variant: inextensional        # rotating (general) | stationary | inextensional
  orders: [2, 3, 4]             # bending orders n
  breathing_mode: false         # n = 0 transverse coordinate
load:                           # operating load (docs/model.md §2.5)
  position: 0.050               # m from the shaft end (beside bearing 1)
scenario:                       # the paper's run-up (§5)
  start: static_equilibrium     # paper (preloaded, at rest) | static_equilibrium
simulation:                     # integrator and sensor sampling
  accelerometer_rate: 64000.0   # Hz
  oversampling: 2               # integrator steps per accelerometer sample (h = 7.81 µs)
  displacement_decimation: 8    # -> shaft displacements at 8 kHz
  speed_decimation: 64          # -> speeds and angles at 1 kHz
  internals_decimation: 64      # -> internals at 1 kHz
  jacobian_every: 4              # steps between refactorisations of W = I − γhJ
  contact_normal_damping: weak   # rosenbrock_w2: strong | weak, the step's damping along each ball's contact normal (docs/engine.md §2.6)
  accelerometer_resonance: 25000.0  # Hz, mounted resonance of each accelerometer (0 = an ideal sensor)
  accelerometer_location: housing  # outer_ring (the paper's sensor) | housing (needs housing.enabled)
background:                     # the machine's own vibration at each accelerometer besides the bearing (docs/model.md §7)
  reference_speed_rpm: 1800.0   # rpm: the levels below are at this shaft speed (CWRU's rig runs at 1730-1797 rpm)
  shaft_harmonics: [0.25, 0.12, 0.05]   # m/s^2 RMS of the 1x, 2x, 3x shaft-speed lines (imbalance, misalignment; ∝ speed²)
  shaft_harmonic_phases_deg: [0.0, 60.0, 120.0]  # deg, each line's phase against the rotor's body angle
  electrical_frequency: 120.0   # Hz: the motor's electromagnetic line (twice a 60 Hz supply)
  electrical_amplitude: 0.05    # m/s^2 RMS of that line
  broadband_rms: 0.6            # m/s^2 RMS of the structure-borne noise at the reference speed (∝ speed)
  broadband_band: [200.0, 30000.0]  # Hz: its band, through the sensor's 25 kHz resonance
  broadband_corner: 2000.0      # Hz: above it the noise falls 6 dB per octave (0: flat). With these levels a
                                # healthy run's 0-6 kHz band at 1800 rpm: 0.61 m/s^2 RMS, kurtosis 2.95, crest 4.53
                                # (CWRU's healthy drive end, 12 kHz: 0.61, 2.98, 4.58; docs/datasets.md §5)
housing:                        # each bearing's housing (docs/model.md §7.2); disabled: the ring's centre fixed (paper)
  enabled: true                 # an illustrative small pedestal housing (a measured housing's FRF gives its own modes)
