# rotor_rig study variant: config/study/integrated_lobe.yaml with the lobe scaled down to take 2.5 nm (1e-5 of the pit's depth) out of δ per passage at the rated speed: the imbalance that would unload a contact in ≈ 600 of its passages, ≈ 16 s (reading iii; docs/reproduction.md: integrated contacts).
# integrated_lobe.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: integrated_lobe.yaml

damage:
  source_velocity: 2.1e-6       # the study: m/s, a step of 2.5 nm per passage
