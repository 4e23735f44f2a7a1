# rotor_rig 'cwru_like' preset: the data-set preset (config/dataset.yaml: dynamic balls, the
# second-order Rosenbrock-W step at h = 7.81 µs with weak normal damping, oil — a spring preload
# here in place of its CN clearance, below —, race waviness, a G16 ball set, the machine's
# background, each ring in a housing) rebuilt round
# the Case Western Reserve University Bearing Data Center's rig (engineering.case.edu/
# bearingdatacenter: a 2 hp Reliance motor, its drive-end bearing a 6205-2RS JEM SKF; docs/model.md
# §3.16, docs/datasets.md). What is CWRU's, what is derived, what is chosen or FITTED:
#
# - bearing: the drive-end 6205 by `geometry: catalogue` (9 balls of 0.3126 in on a 1.537 in pitch
#   circle, CWRU's; groove conformities 0.52/0.53, typical deep-groove values, not SKF's), its race
#   Hertz constants by `stiffness_model: hertz` (Hamrock & Brewe: κ_i = 2.548e10, κ_o = 2.316e10
#   N/m^1.5 for E = 210 GPa, ν = 0.25; docs/model.md §3.16). The model has one bearing type for
#   both positions: bearing 2 is a 6205 too, not CWRU's fan-end 6203.
# - shaft: one diameter in the model; 0.025 m, the 6205's bore (25 mm). The motor's rotor is not
#   published: length, bearing positions and the disc (its rotor's mass, 2.45 kg) are the dataset
#   preset's; the imbalance G 6.3 at 3600 rpm for this 4.75 kg rotor (m ε = 8e-5 kg m).
# - speed: CWRU's 1797 rpm at 0 hp (1772, 1750, 1730 rpm at 1, 2, 3 hp). The motor load as the
#   brake torque P/ω: 0 N m at 0 hp (4.02 N m at 1 hp/1772 rpm, 8.14 at 2 hp/1750, 12.35 at
#   3 hp/1730): `--set scenario.target_speed_rpm=1772 --set load.brake_torque=4.02` for 1 hp.
# - radial load: CHOSEN, not measured — CWRU does not publish its bearings' load (the motor is
#   coupled to the torque transducer and the dynamometer, no belt: its rotor's weight and the
#   coupling's forces). 100 N beside bearing 1 (with the rotor's weight ≈ 116 N on the drive-end
#   bearing by the lever rule): the load at which the dataset preset's healthy band is Gaussian
#   (docs/datasets.md §5), above the 50 N under which the model's ball train breaks loose in a
#   clearance (docs/model.md §3.12).
# - preload 50 N in every race contact, no clearance: CHOSEN. An electric motor carries its
#   bearings on a wave spring's axial preload (SKF's guideline for deep-groove bearings on springs:
#   F = k d, k = 0.005-0.01, d the bore in mm: 125-250 N for the 6205; at the unloaded contact
#   angle of a CN 6205, ≈ 9°, 125 N loads each of the 9 balls with ≈ 88 N). The planar model has
#   no axial direction, so the spring's share stands in as a radial preload of every contact, at
#   the lower end (50 N): every ball is loaded all round the turn, as CWRU's inner-race records
#   show an impact at every ball pass, not only in a light radial load's zone. CWRU's motor's
#   preload is not published. The oil's viscosity (VG 100) FITTED for the dataset preset
#   (docs/model.md §3.13), not re-fitted here.
# - cage: mass and inertia scaled from the paper's 6202 cage by pitch × ball diameter (28.8 g,
#   1.10e-5 kg m^2), not measured; the pocket contact (stiffness_cage) the paper's.
# - outer ring: the band from the outer race to the outer diameter, as the paper builds its 6202's
#   (h = D/2 − r_o = 2.510 mm, a = (D/2 + r_o)/2 = 24.745 mm), derived from the catalogue row.
# - accelerometer: one at 12 o'clock (90°, +Y against gravity: bearing1_90deg_radial) on each
#   housing, as CWRU's drive-end and fan-end sensors; recorded at 64 kHz. Exports at CWRU's 12 kHz
#   (a sweep's `export: {sample_rate: 12000}`; its drive-end 48 kHz records: `sample_rate: 48000`).
#   The housing is the dataset preset's illustrative pedestal, not CWRU's motor housing.
# - background: the dataset preset's levels, FITTED so that the 6202 rig's healthy 0-6 kHz band
#   matches CWRU's healthy drive end at 1800 rpm (docs/datasets.md §5); not re-fitted for this rig.
# - fault: CWRU's EDM faults are round holes of 0.007, 0.014, 0.021 in (0.18, 0.36, 0.53 mm)
#   diameter, 0.011 in (0.28 mm) deep: `damage.pit_shape: round` (docs/model.md §3.5: narrower than
#   the contact ellipse's long axis, the ball rides the rim and the hole takes the Hertz pressure it
#   covers), damage.width its diameter, 0.18 mm; `--set damage.width=0.36e-3` or `0.53e-3` for the
#   others.
# - a ball's hole off the rolling track (docs/model.md §3.5): damage.track_drift 0, the ball's spin
#   axis fixed in it. A wandering track (0.01 and 0.1 rad per radian the ball turns, CHOSEN values)
#   brought the ball faults' RMS and envelope line to CWRU's but their kurtosis to 23-155 against
#   CWRU's 3-9, and the sim-to-real benchmark from 62.5 % to 40-50 % (docs/datasets.md §7).
# - duration 10 s: a CWRU 12 kHz record's length (≈ 121 000 samples).
# SI units throughout (angles in degrees where the key ends in _deg). Every key is required unless
# its source (bearing.geometry, contact.stiffness_model) fills it.

material:                       # steel: shaft, disc, balls, rings
  youngs_modulus: 210.0e9       # Pa
  poisson_ratio: 0.25           # -
  density: 7810.0               # kg/m^3

gravity:
  magnitude: 9.81               # m/s^2 (0 switches gravity off)
  direction: [0.0, -1.0]        # unit vector (X, Y): gravity acts along -Y

rotor:
  shaft:
    diameter: 0.025             # m: the 6205's bore (the model's shaft has one diameter)
    length: 0.600               # m
    flexible_modes: 5           # free-free flexible modes per plane (N); + 2 rigid
    basis: free_free            # free_free (paper) | free_free_attachment
    modal_damping: 0.1          # Table 1's modal damping coefficient, on the flexible modes
    modal_damping_reading: ratio  # ratio (ζ on each free-free mode) | mass_normalised_coefficient (1/s)
  bearing_positions: [0.010, 0.590]   # m from the shaft end
  discs:
    - position: 0.300           # m
      diameter: 0.200           # m
      thickness: 0.010          # m
      bore_diameter: 0.0        # m (0 = solid disc, as in the paper)
  imbalances:
    - mass: 0.008               # kg (G 6.3 at 3600 rpm for the 4.75 kg rotor: m ε ≈ 8e-5 kg m)
      radius: 0.010             # m
      phase_deg: 0.0            # deg, body angle
      position: 0.300           # m
  imbalance_model: exact        # exact (point mass in T) | paper (eq. 11 force only)

bearing:
  designation: "6205"
  geometry: catalogue                   # the dimensions from the catalogue by designation (docs/model.md §3.16): CWRU's drive-end 6205-2RS JEM SKF
  ball_diameter_variation: 0.8e-6       # m, the set's diameter spread: ISO 3290-1 grade G16 (V_DwL 0.8 µm; docs/model.md §3.15)
  ball_set_seed: 1                      # the order of the diameters round the cage
  clearance: 0.0                        # m, diametral radial clearance P_d: none, the spring's preload takes it up (contact.preload)
  ball_model: dynamic                # dynamic (paper: every ball a rigid body) | quasi_static
  cage:
    mass: 0.0288                # kg, scaled from the 6202's by pitch x ball diameter (not measured)
    moment_of_inertia: 1.10e-5  # kg m^2, the same scaling (m r_p^2)
    pocket_clearance: 0.0002    # m, total
    pocket_shape: spherical     # flat (the paper's two flat sides) | spherical (a pressed-steel cage's pocket, radius r_b + c_p/2): the pocket's oil film (docs/model.md §3.17)
    guidance_stiffness: 1.0e6   # N/m
    guidance_damping: 24.0      # N s/m
    rotational_damping: 5.0e-4  # N m s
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
  preload: 50.0                 # N, every race contact at the paper start: CHOSEN, the motor's wave-spring preload (header)
  stiffness_model: hertz        # stiffness_inner/outer derived from the 6205's geometry and the steel (Hamrock & Brewe; docs/model.md §3.16)
  stiffness_cage: 2.751e9       # N/m^1.5
  damping: 36.0                 # N s/m
  damping_model: in_contact     # paper (regardless of clearance) | in_contact (needed with a clearance)
  oil_viscosity: 0.087          # Pa s, lubricant η: ISO VG 100 at 40 °C (a bearing grease's base oil), a squeeze film across open gaps; FITTED: the grade picked after VG 32 (0.0275) left the balls rattling (docs/model.md §3.13)
  friction_normal: clipped      # the normal force friction multiplies: clipped, max(N, 0) | paper, eq. 26 unclipped (κδ^1.5 H(δ) + c δ̇)
  causality: geometric          # geometric (δ from positions) | integrated (δ a state: the paper's bond graph)
  friction:                     # Kragelsky, paper eq. 25
    a: -0.1                     # -
    b: 22.28                    # s/m
    c: 181.46                   # s/m
    d: 0.1                      # -

damage:
  enabled: false                # spall present at t = 0 (toggled at run time by a service)
  bearing: 1                    # 1 (at rotor.bearing_positions[0]) or 2
  location: inner_race          # inner_race | outer_race | ball
  depth: 0.28e-3                # m: CWRU's EDM faults, 0.011 in deep
  width: 0.18e-3                # m: CWRU's 0.007 in (0.18 mm; 0.36, 0.53 mm the larger ones), the EDM hole's diameter
  pit_shape: round              # across_track (a spall across the race: the ball falls in) | round (an EDM hole inside the contact ellipse, docs/model.md §3.5)
  phase_deg: 50.0               # deg
  track_offset_deg: 0.0         # deg, ball: the round pit's angle from the ball's rolling track at spin angle 0
  track_drift: 0.0              # rad/rad, ball: the track's drift over the ball per radian of its spin (0: axis fixed in the ball; header)
  formulation: pit_geometry     # pit_geometry (the pit in the contact geometry) | velocity_source (paper §3.5)
  source_speed: passing         # velocity_source's ẋ: passing (the ball's own) | rated (nominal at the target speed)
  source_profile: two_lobes     # velocity_source's v_D over the spall: two_lobes (down, then up: Fig. 5(b)) | one_lobe (one sign)
  source_velocity: 0.015        # m/s, |v_D| on the profile's flat at the rated speed (source_speed rated or one_lobe; Fig. 5(b)'s ordinate)
  source_width: 3.0e-3          # m, the velocity source's span on the inner race (Fig. 5(b): ±φ of passing angle is 2 r_i φ)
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
  variant: inextensional        # rotating (general) | stationary | inextensional
  thickness: 2.51008e-3         # m: D/2 - r_o of the 6205 (the band from the race to the outer diameter)
  mean_radius: 24.74496e-3      # m: (D/2 + r_o)/2
  angular_velocity: 0.0         # rad/s
  circumferential_stiffness: 0.0  # N/m^3, distributed (k_θ)
  transverse_stiffness: 0.0     # N/m^3, distributed (k_R)
  modal_damping_ratio: 0.02     # -
  orders: [2, 3, 4]             # bending orders n
  breathing_mode: false         # n = 0 transverse coordinate

load:                           # operating load (docs/model.md §2.5)
  radial_force: 100.0           # N, static radial load on the shaft: CHOSEN (CWRU publishes none; header)
  direction_deg: -90.0          # deg from +X toward +Y (-90: along gravity)
  position: 0.050               # m from the shaft end (beside bearing 1)
  brake_torque: 0.0             # N m, load torque opposing the spin: CWRU's 0 hp (1, 2, 3 hp: 4.02, 8.14, 12.35 N m)

scenario:                       # the paper's run-up (§5)
  start: static_equilibrium     # paper (preloaded, at rest) | static_equilibrium
  target_speed_rpm: 1797.0      # rpm: CWRU's 0 hp speed (1772, 1750, 1730 rpm at 1, 2, 3 hp)
  duration: 10.0                # s: a CWRU 12 kHz record's length
  max_motor_torque: 20.0        # N m, the motor's limit (larger commands are rejected)

simulation:                     # integrator and sensor sampling
  integrator: rosenbrock_w2      # second-order Rosenbrock-W step (docs/engine.md §2) | linearly_implicit_euler
  accelerometer_rate: 64000.0   # Hz
  oversampling: 2               # integrator steps per accelerometer sample (h = 7.81 µs)
  displacement_decimation: 8    # -> shaft displacements at 8 kHz
  speed_decimation: 64          # -> speeds and angles at 1 kHz
  internals_decimation: 64      # -> internals at 1 kHz
  sensor_angles_deg: [90.0]     # deg: one accelerometer at 12 o'clock on each housing (+Y, against gravity), as CWRU's
  jacobian_every: 4              # steps between refactorisations of W = I − γhJ
  impact_substeps: 1             # rosenbrock_w2: sub-steps for the balls at a defect (1: none, docs/engine.md §2.7)
  impact_margin: 0.0002          # s, how long before and after the defect a ball is sub-stepped
  contact_normal_damping: weak   # rosenbrock_w2: strong | weak, the step's damping along each ball's contact normal (docs/engine.md §2.6)
  accelerometer_noise: 0.02      # m/s^2 RMS per channel: a MEMS vibration sensor's floor (≈ 2 mg)
  noise_seed: 1                 # sensor noise seed (same seed, same noise)
  accelerometer_resonance: 25000.0  # Hz, mounted resonance of each accelerometer (0 = an ideal sensor)
  accelerometer_resonance_damping: 0.05  # -, its damping ratio
  tachometer_pulse_deg: 10.0     # deg, width of the once-per-revolution tachometer pulse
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
  seat_stiffness: 1.0e9         # N/m, outer ring to bore, per direction
  seat_damping: 100.0           # N s/m
  mode_frequencies: [1800.0, 4500.0, 8200.0]  # Hz, the housing's modes at its bore
  modal_masses: [0.6, 0.25, 0.1]  # kg, each mode's effective mass at the bore
  modal_damping_ratio: 0.03     # -
  sensor_participation: [1.0, 0.7, -0.5]  # accelerometer motion per unit bore motion of each mode
