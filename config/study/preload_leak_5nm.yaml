# rotor_rig study variant: a preload that leaks — config/paper_20sim.yaml with every Hertz contact's δ an integrated state (the paper's C elements, §5) and a velocity source of one sign (reading iii: one lobe, which Fig. 5(b) does not support — its ordinate is symmetric) taking a step A out of δ at every passage. A = 5 nm is FITTED: chosen to lose the preload in ≈ 5 s, the paper's slip onset (2.5 / 5 / 18 nm give cage/shaft 0.455 / 0.470 / 0.563 at 25.3 s); the paper gives no such parameter (docs/reproduction.md: a preload that leaks; docs/model.md §3.11).
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

contact:
  causality: integrated         # study: the paper's C-element contacts (docs/model.md §3.11)
damage:
  source_speed: rated           # study: the lobe a velocity over the passing angle, its flat at source_velocity
  source_profile: one_lobe      # study: one lobe of one sign (reading iii; not Fig. 5(b), whose profile is symmetric)
  source_velocity: 4.2e-6       # study: FITTED, m/s: a step A = 5 nm per passage at the rated speed (fitted to the paper's slip onset)
