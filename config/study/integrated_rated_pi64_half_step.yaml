# rotor_rig study variant: config/paper_20sim.yaml with integrated contacts (the paper's C-element Hertz displacements) and the velocity source read as a function of the passing angle alone (reading ii) at Fig. 5(b)'s scale: two lobes of 0.015 m/s over ±π/64 of passing angle (Fig. 5(b)'s inner ticks; 0.95 mm of race), at half the preset's step (h = 0.651 µs) (docs/model.md §3.11, docs/reproduction.md: the paper's source at the paper's scale).
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

contact:
  causality: integrated         # the study: the paper's C-element contacts (docs/model.md §3.11)
damage:
  source_speed: rated           # study: v_D a function of the passing angle alone (reading ii)
  source_width: 9.4969e-04      # study: m, 2 r_i π/64: the profile over Fig. 5(b)'s ±π/64 of passing angle
simulation:
  oversampling: 30              # study: integrator steps per accelerometer sample (h = 0.651 µs, half the preset's)
