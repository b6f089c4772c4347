# Ablation, not a thesis case: the support ankle's ZMP compensator (thesis Table 5.1) switched
# off, damping kept. Without it the swung hip carries the centre of mass off the toe of the
# support sole, so moves past about 31.5 deg fall: each fall is a row with Stable = False in the
# Intermediate workbook, the robot is restored and the agent stays. Shows where physics, not the
# grid rules, decides the iterations (README "What physics changes").
physics:
  zmp_gain_sagittal_rad_per_m: 0.0
