# Thesis 9.1.1 Case I (Tables 9.1, 9.3; Figs 9.4, 9.5): a 9-state grid, distance 8 from start
# to goal, r ~ U(0, 1), actions {0, 1}. The early 9-state code has no stay limit: a "stay" can
# repeat (Table 9.3 shows 11 stays in a row), so the stay rule is switched off.
task:
  stay_limit: null
  execution_start: [1, 7]
joints:
  hip: {start_deg: -45.0, goal_deg: 45.0, states: 9}
  knee: {start_deg: 0.0, goal_deg: 90.0, states: 9}
  ankle: {start_deg: -30.0, goal_deg: 30.0, states: 9}
