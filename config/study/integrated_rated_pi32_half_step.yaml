# rotor_rig study variant: config/paper_20sim.yaml with integrated contacts (the paper's C-element Hertz displacements) and the velocity source read as a function of the passing angle alone (reading ii) at Fig. 5(b)'s scale: two lobes of 0.015 m/s over ±π/32 of passing angle (Fig. 5(b)'s whole axis; 1.90 mm of race), at half the preset's step (h = 0.651 µs) (docs/model.md §3.11, docs/reproduction.md: the paper's source at the paper's scale).
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

contact:
  causality: integrated         # the study: the paper's C-element contacts (docs/model.md §3.11)
damage:
  source_speed: rated           # study: v_D a function of the passing angle alone (reading ii)
  source_width: 1.8994e-03      # study: m, 2 r_i π/32: the profile over Fig. 5(b)'s whole ±π/32 axis
simulation:
  oversampling: 30              # study: integrator steps per accelerometer sample (h = 0.651 µs, half the preset's)
