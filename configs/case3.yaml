# Thesis 9.1.1 Case III (Table 9.6; Fig 9.7): as Case I without action 0 ("stay"): every step
# advances, so the goal of the 9-state grid is reached in exactly 8 iterations.
task:
  actions: [1]
  stay_limit: null
  execution_start: [1, 7]
joints:
  hip: {start_deg: -45.0, goal_deg: 45.0, states: 9}
  knee: {start_deg: 0.0, goal_deg: 90.0, states: 9}
  ankle: {start_deg: -30.0, goal_deg: 30.0, states: 9}
