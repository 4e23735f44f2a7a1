# rotor_rig study variant: config/study/integrated_lobe.yaml with Fig. 5(b)'s ordinate read in mm/s (0.015 mm/s on the flat): the lobe takes 18 nm out of δ per passage at the rated speed (reading iii; docs/reproduction.md: integrated contacts).
# integrated_lobe.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: integrated_lobe.yaml

damage:
  source_velocity: 1.5e-5       # the study: m/s, a step of 18 nm per passage
