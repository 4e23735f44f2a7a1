# rotor_rig study variant: config/paper_20sim.yaml with integrated contacts (the paper's C-element Hertz displacements) and the velocity source read as a function of the passing angle (reading ii) at the amplitude of the depth's slope, 2 h_d |ẋ_rated| / (w_d (1 − 0.1)) = 0.417 m/s — Table 1's 0.25 mm taken out at the spall's centre, 28× Fig. 5(b)'s 0.015 m/s (docs/model.md §3.11, docs/reproduction.md: integrated contacts).
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

contact:
  causality: integrated         # the study: the paper's C-element contacts (docs/model.md §3.11)
damage:
  source_speed: rated           # study: v_D a function of the passing angle alone (reading ii)
  source_velocity: 0.41713      # study: m/s, the depth's slope at the rated passing speed (Table 1's h_d = 0.25 mm over 3 mm; 28× Fig. 5(b))
