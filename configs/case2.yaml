# Thesis 9.1.1 Case II (Tables 9.2, 9.4; Fig 9.6): as Case I but the random number is drawn
# from 0.4..0.6 only. Once epsilon decays below 0.4 the agent always exploits, and "stay"
# (action 0) holds the best value, so it stays put until epsilon < 1e-5 ends the episode.
agent:
  random_low: 0.4
  random_high: 0.6
task:
  stay_limit: null
  execution_start: [1, 7]
joints:
  hip: {start_deg: -45.0, goal_deg: 45.0, states: 9}
  knee: {start_deg: 0.0, goal_deg: 90.0, states: 9}
  ankle: {start_deg: -30.0, goal_deg: 30.0, states: 9}
