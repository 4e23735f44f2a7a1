# rotor_rig damaged-bearing study: config/paper_20sim.yaml with the preload lowered to 2 N per contact — the traction margin removed (where the train breaks free, docs/reproduction.md).
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

contact:
  preload: 2.0                  # study: N, below the ≈ 5 N where the train breaks free
