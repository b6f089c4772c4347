<?xml version="1.0"?>
<!--
  biped12: a 12-DOF variant of the thesis biped (Sharma 2021, ch. 3.1 / 5.1) that GOES BEYOND
  THE THESIS: Table 3.2 has no ankle roll. Added: ankle roll -30..30 deg (eversion +), hip roll
  -45..45 deg (the thesis: 0..45), and a stance wide enough to turn in (hips at y = +-0.11 m,
  soles centred under the ankles, 130 mm apart). Everything else is the thesis robot below.
  SI units (m, kg, rad). Frames: x forward, y left, z up. Generated once from the numbers
  below; urdf/README.md explains every choice at more length.

  Interpretations of Table 3.1 (mm):
  * foot 240 long x 90 wide x 100 high -> foot box 0.24 x 0.09 x 0.10; the ankle axis sits on
    the top face, 30 mm behind the box centre (heel shorter than forefoot); biped12: the sole
    is centred under the ankle sideways (the thesis robot's sits 32.5 mm medially).
  * lower leg 380 high, "diameter" 370; upper leg 380 high, "diameter" 480: a 370/480 mm
    diameter is impossible on a 380 mm segment, so they are read as circumferences
    (thesis digest section 2): shank cylinder diameter 0.370/pi = 0.118 m, thigh 0.480/pi = 0.153 m.
  * torso "length" 330 is read as the hip-to-hip (lateral) extent and "width" 150 as its depth
    (front-back), so that both 153 mm thighs fit under it; the torso height (0.20 m) is not in
    the thesis (our choice). Hip joint centres at y = +-0.11 on the torso's bottom face (biped12).
  * Standing hip height = 0.38 + 0.38 + 0.10 = 0.86 m.
  Masses: de Leva (1996) segment mass fractions of a 50 kg reference body:
    torso = trunk 43.46 % (it carries the camera, battery and computer of the missing upper
    body) minus the four 0.2 kg hip-motor links and the 0.1 kg camera; thigh 14.16 %,
    shank 4.33 % (biped12: less the 0.1 kg ankle-roll link), foot 1.37 %. Inertias are those of the uniform solids (box / cylinder).
  Collision: torso box, thigh cylinder starting 80 mm below the hip axis (so a 45 deg hip
    swing does not dig into the torso), shank cylinder, foot box; the hip-motor links and
    the camera have none. Load with URDF_USE_SELF_COLLISION_EXCLUDE_PARENT; the shank-foot
    pair (joined through the shapeless ankle link) is excluded by the simulator.
  Joints (Table 3.2 "proposed humanoid leg" ranges; effort/velocity are our choice):
    hip yaw   -45..45  (as table)             60 N m, 6 rad/s
    hip roll  -45..45  (table 0..45; biped12 rolls both ways)               150 N m
    hip pitch -45..100 (table -15..100; widened to admit the -45..45 learning grid) 150 N m
    knee       0..100  (as table; admits the 0..90 grid)                     150 N m
    ankle     -30..30  (table -20..30; widened to admit the -30..30 grid)    100 N m
    ankle roll -30..30 (not in the thesis; biped12)                          100 N m
  Sign convention (both legs, mirrored): + hip pitch = flexion (thigh forward),
    + knee = flexion (shank backward), + ankle = dorsiflexion (toes up),
    + hip roll = abduction (leg outward), + hip yaw = toe-out,
    + ankle roll = eversion (sole turns outward).
  Joint damping 1 N m s/rad: Appendix D bipedalparameters.m.
  camera_link: fixed on the torso front face, looking forward (+x), pitched 35 deg down (biped12:
  at its walking height it sees the ground from 0.5 m to beyond 4 m ahead).
-->
<robot name="biped12">
