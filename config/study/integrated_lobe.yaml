# rotor_rig study variant: config/paper_20sim.yaml with integrated contacts (the paper's C-element Hertz displacements) and the velocity source read as one lobe of one sign (a misreading of Fig. 5(b), whose ordinate is symmetric: docs/model.md §3.11), v_D below zero all through a passage, 0.015 m/s on its flat at any speed (reading iii; docs/model.md §3.11, docs/reproduction.md: integrated contacts).
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

contact:
  causality: integrated         # the study: the paper's C-element contacts (docs/model.md §3.11)
damage:
  source_speed: rated           # the study: the lobe a velocity over the passing angle, its flat at source_velocity
  source_profile: one_lobe      # the study: one lobe of one sign (reading iii; not Fig. 5(b), whose profile is symmetric)
