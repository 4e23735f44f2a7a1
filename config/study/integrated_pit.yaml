# rotor_rig study variant: config/paper_20sim.yaml with integrated contacts (the paper's C-element Hertz displacements) and the spall as the pit geometry (docs/model.md §3.11, docs/reproduction.md: integrated contacts).
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

contact:
  causality: integrated         # the study: the paper's C-element contacts (docs/model.md §3.11)
damage:
  formulation: pit_geometry     # the study: the pit in the contact geometry (integrated, it loses the preload: docs/reproduction.md)
