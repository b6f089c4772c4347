# biped configuration. Every value: what it is; [where the default comes from].
run:
  seed: 0  # seed of every random draw in a run (SeedSequence root) [our choice]
  backend: pybullet  # environment backend: pybullet (URDF biped physics) or grid (the exact replica of the thesis code) [design card; README Physics]
  scenario: default  # lookup-store scenario key (the ball position, thesis 9.3.1) [our choice]
  leg: left  # leg whose joints learn first (thesis 9.3: left, then right) [our choice]
  max_records: 5000000  # most record rows (steps and Q snapshots) a run may hold; a run that could exceed it is refused before it starts [our choice: about 1 GB of memory (README Bad input)]
agent:
  variant: thesis  # thesis (faithful), standard (constant epsilon, random ties) or value-decay [digest §4; README Does forgetting help? for the others]
  alpha: 0.99  # learning rate (the code's value; the text also says 0.9, 0.5) [App. D QLearn_episodic_*.m, digest §4]
  gamma: 0.9  # discount factor [App. D]
  epsilon: 0.5  # exploration threshold, reset at each episode start [App. D]
  epsilon_decay: 0.98  # epsilon multiplier after every counted step [App. D]
  epsilon_min: 1.0e-05  # an episode ends once epsilon falls below this [App. D]
  random_low: 0.0  # lower bound of the per-step random number r [9.1.1 Case II]
  random_high: 1.0  # upper bound of the per-step random number r [9.1.1 Case II]
  exploit_last_episode: true  # the last episode always exploits [App. D]
  value_decay: 0.9  # value-decay variant: Q *= this between episodes [Yen & Hickey 2004; README Does forgetting help?]
task:
  actions: [0, 1]  # action values, grid steps per action [App. D; 9.1.1 Case III drops 0]
  stay_limit: 3  # consecutive stays that force one step forward (null: off) [App. D QLearn_episodic_*.m]
  reward_rate: null  # reward = exp(-rate*distance); null reuses agent.alpha [App. D (the code reuses learnRate)]
  goal: null  # 1-based goal state a run starts with (null: the last grid state, as the thesis) [App. D (the last state); other goals are beyond the thesis]
  goal_shift: null  # dynamic scenario: [episode, 1-based goal state] from that episode on (null: off) [beyond the thesis: its motivation for forgetting (7.8)]
  max_steps: null  # most moves of one learning episode (null: the epsilon floor or the stay rule bounds it) [our choice; the thesis's bound is its epsilon floor (App. D: epsilon < 1e-5)]
  execution_start: [1, 18]  # execution start index range, 1-based inclusive [App. D QLearn_execution_*.m, 9.3.3]
joints:  # learning grid per joint; urdf_joint is prefixed with the leg [App. D, digest §2]
  hip: {goal_deg: 45.0, start_deg: -45.0, states: 21, urdf_joint: hip_pitch}
  knee: {goal_deg: 90.0, start_deg: 0.0, states: 21, urdf_joint: knee_pitch}
  ankle: {goal_deg: 30.0, start_deg: -30.0, states: 21, urdf_joint: ankle_pitch}
physics:
  urdf: null  # Robot model: unset (null) for the one shipped with biped (a copy of urdf/biped.urdf), or a path to your own URDF (relative to the current directory). [thesis 3.1, Tables 3.1/3.2 (see urdf/README.md)]
  time_step_s: 0.004166666666666667  # Physics time step (s). [our choice (PyBullet default)]
  solver_iterations: 50  # Constraint solver iterations per step. [PyBullet default]
  gravity_mps2: 9.81  # Gravitational acceleration (m/s^2), along -z. [physics]
  lateral_friction: 0.8  # Coulomb friction of feet and ground (PyBullet has one coefficient: the static one). [App. D bipedalparameters.m mu_s = 0.8 (mu_k = 0.6 has no PyBullet equivalent)]
  contact_stiffness_n_per_m: 0.0  # Foot/ground contact stiffness (N/m); 0 keeps PyBullet's rigid contact. [our choice: App. D's 2500 N/m belongs to a centimetre-scale model of well under 1 kg and would sink this 42 kg robot by centimetres (urdf/README.md)]
  contact_damping_n_s_per_m: 0.0  # Foot/ground contact damping (N s/m); used only with a non-zero stiffness. [App. D contact_damping = 100 (applies with its stiffness only)]
  joint_damping_n_m_s: 1.0  # Viscous damping of every joint (N m s/rad). [App. D joint damping = 1]
  position_gain: 0.2  # PyBullet position-control gain (Kp of the motor constraint). [our choice]
  velocity_gain: 1.0  # PyBullet position-control velocity gain (Kd of the motor constraint). [our choice]
  max_joint_speed_rad_s: 1.0  # Speed limit of a commanded joint move (rad/s). [our choice (URDF allows 6)]
  effort_limits_n_m:  # Motor torque limits (N m) per joint of each leg; never above the URDF's effort limits. [our choice, equal to urdf/biped.urdf]
    hip_yaw: 60.0
    hip_roll: 150.0
    hip_pitch: 150.0
    knee_pitch: 150.0
    ankle_pitch: 100.0
  settle_velocity_rad_s: 0.05  # A move has settled when every joint and the torso rotate slower than this (rad/s). [our choice]
  max_settle_s: 1.5  # A move stops settling after this much simulated time (s). [our choice]
  settle_check_steps: 6  # Physics steps between settle checks and compensator updates. [our choice]
  zmp_margin_m: 0.01  # The ZMP must stay this far inside the support polygon (m). [criterion thesis 4.7, 9.4.4; the 1 cm margin is our choice]
  torso_tilt_limit_deg: 15.0  # Torso tilt from vertical beyond which the robot counts as fallen (deg). [our choice]
  torso_min_height_m: 0.75  # Torso origin height below which the robot counts as fallen (m). [our choice]
  support_leg: auto  # Leg that carries the robot while a joint learns: 'auto' (the other leg), 'left' or 'right'. [thesis 5.4.2 stages 1/3 (one leg lifted at a time)]
  stand_deg:  # Two-leg standing pose of both legs (deg). [our choice (upright, Table 3.2 zero pose)]
    hip_yaw: 0.0
    hip_roll: 0.0
    hip_pitch: 0.0
    knee_pitch: 0.0
    ankle_pitch: 0.0
  swing_deg:  # Pose of the lifted (learning) leg's joints that are not learning and not fixed (deg); keeps the foot off the ground over every grid (urdf/README.md). [our choice]
    hip_yaw: 0.0
    hip_roll: 0.0
    hip_pitch: 35.0
    knee_pitch: 70.0
    ankle_pitch: 30.0
  support_deg:  # Starting pose of the support leg (deg); the ZMP compensator then moves its ankle pitch. [our choice]
    hip_yaw: 0.0
    hip_roll: 0.0
    hip_pitch: 0.0
    knee_pitch: 0.0
    ankle_pitch: 0.0
  zmp_gain_sagittal_rad_per_m: 0.1  # ZMP compensator: change of the support ankle pitch per metre of forward CoM error, at every compensator update (rad/m); it moves the pelvis fore and aft over the sole. [thesis Table 5.1 (ZMP compensator: the pelvis moves to hold the ZMP); gain our choice]
  ankle_damping_s: 0.05  # Damping controller: support ankle target change per torso pitch rate (rad per rad/s = s). [thesis Table 5.1 / eq. 5.15 (u_c = u - k_d theta_dot); k_d our choice]
  sagittal_guide: true  # While a joint learns, a planarizing guide holds the torso's roll, yaw and sideways position, and stability is judged in the sagittal plane. Without it the one-leg stance falls sideways: the legs have no ankle roll (urdf/README.md). [our choice (thesis 5.1: no ankle roll joint)]
  stance_settle_s: 3.0  # Simulated time for the one-leg stance to settle before it is saved (s). [our choice]
vision:
  detector: orb  # feature detector/descriptor: orb, sift, or surf (needs a contrib build with cv2.xfeatures2d) [measured, docs/vision.md; thesis 6.3.1 used SURF]
  n_reference_points: 200  # strongest feature points kept in the reference image [thesis 9.2 Fig 9.8]
  n_scene_points: 400  # strongest feature points kept per scene image or region [thesis 9.2 Fig 9.9]
  match_mode: ratio  # putative matching: ratio (nearest/second-nearest test) or threshold (nearest neighbour under a distance, as thesis App. D) [measured; thesis App. D uses both plain and 'Threshold']
  ratio_threshold: 0.85  # ratio test: keep a match if best < ratio * second best [measured]
  knn_candidates: 2  # putative matches kept per reference point: the k nearest scene points that pass the test (a soccer ball repeats its panels, so the nearest is often a twin of the right one) [measured]
  distance_threshold: 0.45  # threshold mode: max descriptor distance, as a fraction of the descriptor's typical scale (SIFT 512, ORB 256 bits) [measured]
  transform: affine  # model fitted to the matches: affine (6 dof) or similarity (4 dof) [thesis App. D estimateGeometricTransform 'affine']
  reprojection_px: 3.0  # inlier distance in reference pixels [measured]
  max_iterations: 1000  # MSAC samples drawn per region (thesis App. D: MSAC via estimateGeometricTransform) [measured]
  seed: 0  # seed of the MSAC sampling (same frame, same answer) [our choice]
  min_inliers: 7  # fewest inlier matches to accept a detection [measured]
  min_inlier_ratio: 0.15  # fewest inliers as a fraction of putative matches [measured]
  max_anisotropy: 1.8  # verification: largest ratio of the transform's two scale factors (a sphere looks round from anywhere) [measured]
  min_ncc: 0.45  # verification: least normalized cross-correlation between the warped reference and the scene inside the ball [measured]
  reference_scales: [1.0, 0.6, 0.35]  # reference pyramid: scales at which reference features are extracted [measured]
  region_target_px: 160  # candidate regions are resized so the object is this wide [measured]
  region_max_candidates: 4  # most candidate regions examined per frame [measured]
  region_min_px: 10  # smallest candidate region side in the frame (px) [measured]
  region_contrast: 30.0  # local grey-level std that marks a textured candidate region [measured]
  full_frame_fallback: true  # also try the whole frame (thesis pipeline) when no candidate region verifies [thesis 6.4.1]
  refine_outline: true  # refine the centre on the ball's round outline near the matched position (the ball may show another side than the reference) [measured]
  outline_search: 0.8  # outline search window half-size, in ball radii [measured]
  ball_radius_m: 0.11  # soccer-ball radius (size 5 ball) [FIFA size 5; digest §7]
  ball_default_xy: [1.5, 0.0]  # default ball position, world x y (m) [thesis 10.2: one ball straight ahead]
  image_width: 640  # camera image width (px) [our choice]
  image_height: 480  # camera image height (px) [our choice]
  fov_deg: 60.0  # camera vertical field of view (deg) [our choice]
  camera_height_m: 0.95  # default camera height when the URDF has no camera_link [torso front, digest §2 segment heights]
  camera_forward_m: 0.08  # default camera offset ahead of the robot origin (m) [torso front, digest §2 (torso 150 mm deep)]
  camera_pitch_deg: 42.0  # default camera pitch below horizontal (deg): sees the ground from 0.5 m to beyond 2.5 m [our choice]
  near_m: 0.05  # renderer near clipping plane (m) [our choice]
  far_m: 20.0  # renderer far clipping plane (m) [our choice]
  reference_px: 240  # side of the generated reference image (px) [our choice]
  scenario_grid_m: 0.25  # ball positions are rounded to this grid to name the lookup-store scenario [thesis 9.3.1 (scenario = position)]
walk:
  period_s: 1.6  # gait period of the walk (s); the waypoints keep their share [App. D gait (0.8 s) slowed for this 42 kg robot, measured]
  trajectory: tables  # tables (learned lookup tables -> strides) or gait (the continuous thesis gait, the ablation) [thesis 8.1; docs/walk.md]
  guide: sagittal  # sagittal (planarizing guide) or none (falls sideways: no ankle roll) [urdf/README.md]
  table_strides: 50  # learning episodes per segment table [thesis 9.3.2 strides]
  position_gain: 0.3  # motor position gain while walking [our choice (measured, docs/walk.md)]
  velocity_gain: 1.0  # motor velocity gain while walking [our choice (measured, docs/walk.md)]
  max_joint_speed_rad_s: 6.0  # joint speed limit while walking (rad/s) [urdf/biped.urdf velocity limit]
  stand_s: 0.5  # stand still on both feet before walking (s) [thesis 5.4.2]
  blend_cycles: 0.25  # gait amplitude ramps 0 -> 1 over this many periods (a slow ramp scissors the loaded feet: both slide back ~0.07 m unseen) [our choice (measured, docs/walk.md)]
  pitch_p: 0.5  # torso-pitch P: hip target change per rad of torso pitch [thesis Table 5.1 (balance); gain measured]
  zmp_rad_per_m: 0.05  # ZMP compensator: stance-ankle change per m of filtered ZMP ahead of the sole centre [thesis Table 5.1, eq. 5.16]
  zmp_filter_s: 0.05  # low-pass time constant of the measured ZMP (s) [our choice (measured, docs/walk.md)]
  zmp_clip_deg: 5.0  # limit of the ZMP compensator's ankle offset (deg) [our choice (measured, docs/walk.md)]
  touchdown_force_n: 40.0  # a foot is loaded above this normal force (N) [our choice (measured, docs/walk.md)]
  touchdown_ticks: 5  # debounce: ticks above/below the force for a touchdown/lift [our choice (measured, docs/walk.md)]
  touchdown_phase: 0.425  # nominal touchdown, fraction of the swing leg's cycle [measured open loop: 0.68 s of 1.6 s]
  landing_gate: 0.04  # landing timing: the pattern pauses this far (fraction of the period) past the nominal touchdown [thesis Table 5.1]
  max_pause_s: 0.3  # longest landing-timing pause (s) [thesis Table 5.1]
  landing_window: 0.25  # a touchdown counts only this close (fraction of the period) before the gate (rejects bounces) [our choice (measured, docs/walk.md)]
  stop_s: 0.8  # stop blend to standing where the feet landed (s) [thesis 5.4.2]
  settle_max_s: 2.0  # after the stop, wait at most this long to be still (s) [our choice (measured, docs/walk.md)]
  settle_speed_mps: 0.01  # still: torso speed below this (m/s) [our choice (measured, docs/walk.md)]
  max_walk_s: 60.0  # safety cap on walking time (s) [our choice (measured, docs/walk.md)]
  odo_slip_tables_m: 0.0215  # odometry, tables trajectory: stance-foot slide added to each FK step (m), calibrated once in simulation [our choice (measured, docs/walk.md)]
  odo_slip_gait_m: 0.021  # odometry, gait trajectory: stance-foot slide added to each FK step (m), calibrated once in simulation [our choice (measured, docs/walk.md)]
  odo_slip_capped_tables_m: -0.021  # odometry, tables trajectory: stance-foot slide of a step whose swing hip the ball guard held (m), calibrated once in simulation [our choice (measured, docs/walk.md)]
  odo_slip_capped_gait_m: -0.0185  # odometry, gait trajectory: stance-foot slide of a step whose swing hip the ball guard held (m), calibrated once in simulation [our choice (measured, docs/walk.md)]
  stop_carry_m: 0.011  # how far the stop moves the leading toe (m), calibrated [our choice (measured, docs/walk.md)]
  swing_overshoot_m: 0.32  # ball guard: a swing's toe reaches this far past its landing (m), measured by FK [our choice (measured, docs/walk.md)]
  default_step_m: 0.17  # step length assumed before four steady steps (m) [our choice (measured, docs/walk.md)]
  stop_band_m: [0.05, 0.3]  # a walk has reached the ball when the leading toe stops this far from its surface (m) [our choice (thesis 8.1 step 8: stop at the ball)]
  max_range_m: 3.5  # farthest ball (centre, m ahead) a walk sets out for [our choice (measured, docs/walk.md)]
  min_range_m: 0.5  # nearest ball (centre, m ahead): nearer is inside the stop band already or the robot [our choice (measured, docs/walk.md)]
  max_lateral_m: 0.15  # largest sideways ball offset (m): the guided walk is straight [our choice (measured, docs/walk.md)]
  fall_min_torso_z_m: 0.6  # fall test: torso origin below this (m; 0.96 standing) [our choice (measured, docs/walk.md)]
  fall_max_pitch_deg: 45.0  # fall test: torso pitch beyond this (deg) [our choice (measured, docs/walk.md)]
  ball_mass_kg: 0.43  # mass of the ball in the walking world (kg) [FIFA size 5 ball (0.41-0.45 kg)]
  tick_decimation: 4  # ticks.csv keeps every n-th physics step [our choice (measured, docs/walk.md)]
