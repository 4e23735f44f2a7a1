# rotor_rig 'fast' preset: the paper's rig (Table 1) with a lighter model for quick runs —
# quasi-static bearings (massless balls on a kinematic cage, one Hertz pair in series per
# ball: no ball slip, no cage dynamics), inextensional outer ring with orders 2-4 and no
# breathing mode, accelerometers at 25.6 kHz, h = 9.8 µs. Everything else as config/paper.yaml.
# paper.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg); derived quantities
# (masses, inertias, contact radii, preload approach δ0) are computed by the loader.
base: paper.yaml

bearing:
  ball_model: quasi_static           # dynamic (paper: every ball a rigid body) | quasi_static
outer_ring:
  variant: inextensional        # rotating (general) | stationary | inextensional
  orders: [2, 3, 4]             # bending orders n
  breathing_mode: false         # n = 0 transverse coordinate
simulation:                     # integrator and sensor sampling
  integrator: linearly_implicit_euler  # rosenbrock_w2 (second order, dynamic balls) | linearly_implicit_euler
  accelerometer_rate: 25600.0   # Hz
  oversampling: 4               # integrator steps per accelerometer sample (h = 9.766 µs)
  speed_decimation: 25          # -> speeds and angles at 1024 Hz
  internals_decimation: 25      # -> internals at 1024 Hz
  jacobian_every: 4              # steps between rebuilds of each ball's implicit (I − hJ)
