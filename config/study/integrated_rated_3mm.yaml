# rotor_rig study variant: config/paper_20sim.yaml with integrated contacts (the paper's C-element Hertz displacements) and the velocity source read as a function of the passing angle alone (reading ii) at Fig. 5(b)'s scale: two lobes of 0.015 m/s over Table 1's 3 mm spall width (±π/20.3 of passing angle) (docs/model.md §3.11, docs/reproduction.md: the paper's source at the paper's scale).
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

contact:
  causality: integrated         # the study: the paper's C-element contacts (docs/model.md §3.11)
damage:
  source_speed: rated           # study: v_D a function of the passing angle alone (reading ii)
