# rotor_rig study variant: config/paper_20sim.yaml with integrated contacts (the paper's C-element Hertz displacements) and the velocity source read as a function of the passing angle alone (reading ii) at Fig. 5(b)'s scale: two lobes of 0.015 m/s over ±π/32 of passing angle (Fig. 5(b)'s whole axis; 1.90 mm of race), at half the preset's step (h = 0.651 µs) (docs/model.md §3.11, docs/reproduction.md: the paper's source at the paper's scale).
# The paper preset (config/paper.yaml) but for the lines marked 'study:' (docs/reproduction.md, the damaged-bearing study).
# SI units throughout (angles in degrees where the key ends in _deg). Every key is
# required; derived quantities (masses, inertias, contact radii, preload approach δ0)
# are computed by the loader, not stated here.

material:                       # steel: shaft, disc, balls, rings
  youngs_modulus: 210.0e9       # Pa
  poisson_ratio: 0.25           # -
  density: 7810.0               # kg/m^3

gravity:
  magnitude: 9.81               # m/s^2 (0 switches gravity off)
  direction: [0.0, -1.0]        # unit vector (X, Y): gravity acts along -Y

rotor:
  shaft:
    diameter: 0.015             # m
    length: 0.600               # m
    flexible_modes: 5           # free-free flexible modes per plane (N); + 2 rigid
    basis: free_free            # free_free (paper) | free_free_attachment
    modal_damping: 0.013          # study: FITTED to the paper's ≈ 5 s free vibration (ζ = 0.0022 on the first system mode; Table 1 says 0.1)
    modal_damping_reading: ratio  # ratio (ζ on each free-free mode) | mass_normalised_coefficient (1/s)
  bearing_positions: [0.010, 0.590]   # m from the shaft end
  discs:
    - position: 0.300           # m
      diameter: 0.200           # m
      thickness: 0.010          # m
      bore_diameter: 0.0        # m (0 = solid disc, as in the paper)
  imbalances:
    - mass: 0.050               # kg
      radius: 0.015             # m
      phase_deg: 0.0            # deg, body angle
      position: 0.300           # m
  imbalance_model: exact        # exact (point mass in T) | paper (eq. 11 force only)

bearing:
  designation: "6202"
  geometry: stated                      # stated (every dimension below) | catalogue (from the designation: docs/model.md §3.16)
  outer_diameter: 0.035                 # m
  width: 0.011                          # m
  ball_count: 8                         # -
  ball_diameter: 0.005953               # m
  ball_diameter_variation: 0.0          # m, the set's diameter spread (ISO 3290-1 V_DwL; 0: equal balls, the paper)
  ball_set_seed: 1                      # the order of the diameters round the cage
  inner_race_contact_diameter: 0.019347 # m
  outer_race_contact_diameter: 0.031253 # m
  inner_groove_radius: 0.0030465        # m
  outer_groove_radius: 0.0032165        # m
  clearance: 0.0                        # m, diametral radial clearance P_d (0: none, the paper)
  ball_model: dynamic                # dynamic (paper: every ball a rigid body) | quasi_static
  cage:
    mass: 0.014                 # kg
    moment_of_inertia: 2.24e-6  # kg m^2
    pocket_clearance: 0.0002    # m, total
    pocket_shape: flat          # flat (the paper's two flat sides) | spherical (a pressed-steel cage's pocket, radius r_b + c_p/2): the pocket's oil film (docs/model.md §3.17)
    guidance_stiffness: 1.0e6   # N/m
    guidance_damping: 24.0      # N s/m
    rotational_damping: 5.0e-4  # N m s
  waviness:                     # race-radius profiles r + Σ A_k cos(k φ + ψ_k) (docs/model.md §3.10)
    inner:
      orders: []                # lobes per turn k ([] = a round race)
      amplitudes: []            # m, A_k
      phases_deg: []            # deg, ψ_k
    outer:
      orders: []
      amplitudes: []
      phases_deg: []

contact:
  preload: 10.0                 # N, every race contact at the paper start
  stiffness_model: stated       # stated (the two race constants below) | hertz (derived from the geometry and material: docs/model.md §3.16)
  stiffness_inner: 5.096e9      # N/m^1.5
  stiffness_outer: 6.252e9      # N/m^1.5
  stiffness_cage: 2.751e9       # N/m^1.5
  damping: 36.0                 # N s/m
  damping_model: paper          # paper (regardless of clearance) | in_contact
  oil_viscosity: 0.0            # Pa s, lubricant η: with in_contact damping, a squeeze film across open gaps (0: dry, the paper)
  friction_normal: clipped      # the normal force friction multiplies: clipped, max(N, 0) | paper, eq. 26 unclipped (κδ^1.5 H(δ) + c δ̇)
  causality: integrated         # the study: the paper's C-element contacts (docs/model.md §3.11)
  friction:                     # Kragelsky, paper eq. 25
    a: -0.1                     # -
    b: 22.28                    # s/m
    c: 181.46                   # s/m
    d: 0.1                      # -

damage:
  enabled: false                # spall present at t = 0 (toggled at run time by a service)
  bearing: 1                    # 1 (at rotor.bearing_positions[0]) or 2
  location: inner_race          # inner_race | outer_race | ball
  depth: 0.25e-3                # m
  width: 3.0e-3                 # m
  pit_shape: across_track       # across_track (a spall across the race: the ball falls in) | round (an EDM hole inside the contact ellipse, docs/model.md §3.5)
  phase_deg: 50.0               # deg
  track_offset_deg: 0.0         # deg, ball: the round pit's angle from the ball's rolling track at spin angle 0
  track_drift: 0.0              # rad/rad, ball: the track's drift over the ball per radian of its spin (0: axis fixed in the ball)
  formulation: velocity_source  # study: the paper's modulated flow source on δ̇ (§3.5)
  source_speed: rated           # study: v_D a function of the passing angle alone (reading ii)
  source_profile: two_lobes     # velocity_source's v_D over the spall: two_lobes (down, then up: Fig. 5(b)) | one_lobe (one sign)
  source_velocity: 0.015        # study: m/s, Fig. 5(b)'s amplitude on each lobe's flat
  source_width: 1.8994e-03      # study: m, 2 r_i π/32: the profile over Fig. 5(b)'s whole ±π/32 axis
  growth:                       # the defect's growth over running time (docs/model.md §3.14), read by a run-to-failure series
    law: none                   # none | exponential | paris | table
    onset: 0.0                  # s of running time before the defect initiates (healthy until then)
    initial_width: 0.1e-3       # m, its width at initiation
    rate: 0.0                   # 1/s, exponential: dw/dt = rate·w
    paris_coefficient: 0.0      # m per over-rolling cycle at initial_width under reference_load (paris)
    paris_exponent: 3.0         # -, paris: the exponent on the stress-intensity range
    reference_load: 100.0       # N, paris: the bearing's radial load at which paris_coefficient holds
    table_time: []              # s, table: running times, increasing
    table_width: []             # m, table: the width at each (0: healthy), non-decreasing

outer_ring:
  model: flexible               # flexible | rigid
  variant: rotating             # rotating (general) | stationary | inextensional
  thickness: 1.8735e-3          # m
  mean_radius: 16.56325e-3      # m
  angular_velocity: 0.0         # rad/s
  circumferential_stiffness: 0.0  # N/m^3, distributed (k_θ)
  transverse_stiffness: 0.0     # N/m^3, distributed (k_R)
  modal_damping_ratio: 0.02     # -
  orders: [2, 3, 4, 5]          # bending orders n
  breathing_mode: true          # n = 0 transverse coordinate

load:                           # operating load (docs/model.md §2.5)
  radial_force: 0.0             # N, static radial load on the shaft
  direction_deg: -90.0          # deg from +X toward +Y (-90: along gravity)
  position: 0.300               # m from the shaft end
  brake_torque: 0.0             # N m, load torque opposing the spin (a brake)

scenario:                       # the paper's run-up (§5)
  start: paper                  # paper (preloaded, at rest) | static_equilibrium
  target_speed_rpm: 3600.0      # rpm
  duration: 30.0                # s
  max_motor_torque: 20.0        # N m, the motor's limit (larger commands are rejected)

simulation:                     # integrator and sensor sampling
  integrator: rosenbrock_w2      # second-order Rosenbrock-W step (docs/engine.md §2) | linearly_implicit_euler (first order)
  accelerometer_rate: 51200.0   # Hz
  oversampling: 30              # study: integrator steps per accelerometer sample (h = 0.651 µs, half the preset's)
  displacement_decimation: 5    # -> shaft displacements at 10240 Hz
  speed_decimation: 50          # -> speeds and angles at 1024 Hz
  internals_decimation: 5      # -> internals (forces, cage centres, contact sums) at 10240 Hz
  sensor_angles_deg: [0.0, 90.0]  # deg, radial+circumferential accelerometers on each outer ring
  jacobian_every: 4              # steps between refactorisations of W = I − γhJ (balls, cages, rings)
  impact_substeps: 1             # rosenbrock_w2: sub-steps for the balls at a defect (1: none, docs/engine.md §2.7)
  impact_margin: 0.0002          # s, how long before and after the defect a ball is sub-stepped
  contact_normal_damping: strong # rosenbrock_w2: strong | weak, the step's damping along each ball's contact normal (docs/engine.md §2.6)
  accelerometer_noise: 0.02      # m/s^2 RMS per channel: a MEMS vibration sensor's floor (≈ 2 mg)
  noise_seed: 1                 # sensor noise seed (same seed, same noise)
  accelerometer_resonance: 0.0   # Hz, mounted resonance of each accelerometer (0 = an ideal sensor)
  accelerometer_resonance_damping: 0.05  # -, its damping ratio
  tachometer_pulse_deg: 10.0     # deg, width of the once-per-revolution tachometer pulse
  accelerometer_location: outer_ring  # outer_ring (the paper's sensor) | housing (needs housing.enabled)

background:                     # the machine's own vibration at each accelerometer besides the bearing (docs/model.md §7.1)
  reference_speed_rpm: 3600.0   # rpm: the levels below are at this shaft speed
  shaft_harmonics: []           # m/s^2 RMS of the 1x, 2x, ... shaft-speed lines (imbalance, misalignment; ∝ speed²)
  shaft_harmonic_phases_deg: [] # deg, each line's phase against the rotor's body angle
  electrical_frequency: 100.0   # Hz: the motor's electromagnetic line (twice a 50 Hz supply)
  electrical_amplitude: 0.0     # m/s^2 RMS of that line
  broadband_rms: 0.0            # m/s^2 RMS of the structure-borne noise at the reference speed (∝ speed)
  broadband_band: [500.0, 10000.0]  # Hz: its band; all levels 0: the bearing alone, as in the paper
  broadband_corner: 0.0     # Hz: above it the noise falls 6 dB per octave (0: flat)

housing:                        # each bearing's housing (docs/model.md §7.2); disabled: the ring's centre fixed (paper)
  enabled: false
  seat_stiffness: 1.0e9         # N/m, outer ring to bore, per direction
  seat_damping: 100.0           # N s/m
  mode_frequencies: [1800.0, 4500.0, 8200.0]  # Hz, the housing's modes at its bore
  modal_masses: [0.6, 0.25, 0.1]  # kg, each mode's effective mass at the bore
  modal_damping_ratio: 0.03     # -
  sensor_participation: [1.0, 0.7, -0.5]  # accelerometer motion per unit bore motion of each mode
