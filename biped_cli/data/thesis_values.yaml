# The thesis's published results (R. Sharma, PhD thesis, UPES 2021, ch. 9), transcribed as data
# from shared/thesis/DIGEST.md §6. `biped report` compares each with the same measurement on our
# runs (biped_cli/report_compare.py names the metrics).
#
# Every entry: source (table or section), what (plain words), metric (+ its parameters), and
# either `value` (one number) or `range: [low, high]` (the thesis gives a range).
# Episode, state and action numbers are 1-based, as the thesis prints them.
# Learning metrics are read from the 200-stride learning runs: runs of fewer strides with the
# same seed replay the same random numbers, so they are prefixes of it, not extra evidence.

values:
  # -- first episode (Table 9.13; 9.4 text; 9.4.1) -------------------------------------------
  - {source: "9.4 text", what: "hip, iterations in episode 1 (text)", metric: episode, column: iterations, joint: hip, episode: 1, value: 47}
  - {source: "9.4 text", what: "knee, iterations in episode 1 (text)", metric: episode, column: iterations, joint: knee, episode: 1, value: 51}
  - {source: "9.4 text", what: "ankle, iterations in episode 1 (text)", metric: episode, column: iterations, joint: ankle, episode: 1, value: 51}
  - {source: "9.4.1", what: "all joints, iterations in episode 1 ('51-43')", metric: pooled_episode, column: iterations, episode: 1, range: [43, 51]}

  # -- settling (9.4.3, 9.3.2) ---------------------------------------------------------------
  - {source: "9.4.3", what: "hip, typical iterations after episode 10 (median of episodes 11-200)", metric: settled, joint: hip, range: [21, 25]}
  - {source: "9.4.3", what: "knee, typical iterations after episode 10", metric: settled, joint: knee, range: [21, 25]}
  - {source: "9.4.3", what: "ankle, typical iterations after episode 10", metric: settled, joint: ankle, range: [21, 25]}
  - {source: "9.4.3", what: "hip, episode from which it settles ('after about 10')", metric: settle_episode, joint: hip, value: 10}
  - {source: "9.4.3", what: "knee, episode from which it settles", metric: settle_episode, joint: knee, value: 10}
  - {source: "9.4.3", what: "ankle, episode from which it settles", metric: settle_episode, joint: ankle, value: 10}
  - {source: "9.3.2", what: "hip, most iterations in a learning episode", metric: learning_max, joint: hip, range: [51, 52]}
  - {source: "9.3.2", what: "knee, most iterations in a learning episode", metric: learning_max, joint: knee, range: [51, 52]}
  - {source: "9.3.2", what: "ankle, most iterations in a learning episode", metric: learning_max, joint: ankle, range: [51, 52]}
  - {source: "9.3.2", what: "hip, fewest iterations in a learning episode", metric: learning_min, joint: hip, range: [21, 23]}
  - {source: "9.3.2", what: "knee, fewest iterations in a learning episode", metric: learning_min, joint: knee, range: [21, 23]}
  - {source: "9.3.2", what: "ankle, fewest iterations in a learning episode", metric: learning_min, joint: ankle, range: [21, 23]}

  # -- execution (9.3.3, 9.4.4) --------------------------------------------------------------
  - {source: "9.3.3, 9.4.4", what: "hip, fewest execution iterations", metric: execution_min, joint: hip, value: 2}
  - {source: "9.3.3, 9.4.4", what: "hip, most execution iterations", metric: execution_max, joint: hip, value: 18}
  - {source: "9.3.3, 9.4.4", what: "knee, fewest execution iterations", metric: execution_min, joint: knee, value: 2}
  - {source: "9.3.3, 9.4.4", what: "knee, most execution iterations", metric: execution_max, joint: knee, value: 18}
  - {source: "9.3.3, 9.4.4", what: "ankle, fewest execution iterations", metric: execution_min, joint: ankle, value: 2}
  - {source: "9.3.3, 9.4.4", what: "ankle, most execution iterations", metric: execution_max, joint: ankle, value: 18}

  # -- final data (Tables 9.8, 9.10, 9.11) ---------------------------------------------------
  - {source: "Table 9.8", what: "knee episode 1, iterations", metric: episode, column: iterations, joint: knee, episode: 1, value: 51}
  - {source: "Table 9.8", what: "knee episode 1, mean random", metric: episode, column: mean_random, joint: knee, episode: 1, value: 0.55394}
  - {source: "Table 9.8", what: "knee episode 1, total reward", metric: episode, column: total_reward, joint: knee, episode: 1, value: 1.4022}
  - {source: "Table 9.8", what: "knee episode 1, total time (s)", metric: episode, column: total_time_s, joint: knee, episode: 1, value: 0.18134}
  - {source: "Table 9.10", what: "hip episode 200, iterations", metric: episode, column: iterations, joint: hip, episode: 200, value: 21}
  - {source: "Table 9.10", what: "hip episode 200, mean random", metric: episode, column: mean_random, joint: hip, episode: 200, value: 0.54280}
  - {source: "Table 9.10", what: "hip episode 200, total reward", metric: episode, column: total_reward, joint: hip, episode: 200, value: 0.96286}
  - {source: "Table 9.10", what: "hip episode 200, total time (s)", metric: episode, column: total_time_s, joint: hip, episode: 200, value: 0.00615}
  - {source: "Table 9.10", what: "hip episode 200, Q(20,1)", metric: q, joint: hip, episode: 200, state: 20, action: 1, value: 3.715767}
  - {source: "Table 9.10", what: "hip episode 200, Q(20,2)", metric: q, joint: hip, episode: 200, state: 20, action: 2, value: 0}
  - {source: "Table 9.10", what: "hip episode 200, Q(19,1)", metric: q, joint: hip, episode: 200, state: 19, action: 1, value: 3.272123}
  - {source: "Table 9.10", what: "hip episode 200, Q(19,2)", metric: q, joint: hip, episode: 200, state: 19, action: 2, value: 3.482259}
  - {source: "Table 9.11", what: "knee episode 200, iterations", metric: episode, column: iterations, joint: knee, episode: 200, value: 23}
  - {source: "Table 9.11", what: "knee episode 200, mean random", metric: episode, column: mean_random, joint: knee, episode: 200, value: 0.52326}
  - {source: "Table 9.11", what: "knee episode 200, total reward", metric: episode, column: total_reward, joint: knee, episode: 200, value: 0.23914}
  - {source: "Table 9.11", what: "knee episode 200, total time (s)", metric: episode, column: total_time_s, joint: knee, episode: 200, value: 0.00097}
  - {source: "9.4.2", what: "all joints, iterations in episode 200 ('21-23')", metric: pooled_episode, column: iterations, episode: 200, range: [21, 23]}

  # -- the limitation (9.3.2, 9.3.3, abstract) -----------------------------------------------
  - {source: "9.3.3, abstract", what: "hip, execution / learning total time at 150 strides ('about the same')", metric: time_ratio, joint: hip, strides: 150, value: 1.0}
  - {source: "9.3.3, abstract", what: "hip, execution / learning total time at 200 strides", metric: time_ratio, joint: hip, strides: 200, value: 1.0}
  - {source: "9.3.3, abstract", what: "knee, execution / learning total time at 150 strides", metric: time_ratio, joint: knee, strides: 150, value: 1.0}
  - {source: "9.3.3, abstract", what: "knee, execution / learning total time at 200 strides", metric: time_ratio, joint: knee, strides: 200, value: 1.0}
  - {source: "9.3.3, abstract", what: "ankle, execution / learning total time at 150 strides", metric: time_ratio, joint: ankle, strides: 150, value: 1.0}
  - {source: "9.3.3, abstract", what: "ankle, execution / learning total time at 200 strides", metric: time_ratio, joint: ankle, strides: 200, value: 1.0}

# Table 9.13: iterations in learning episodes 1-24, per joint. Expanded into `episode` entries.
table_9_13:
  source: "Table 9.13"
  hip: [43, 37, 29, 33, 33, 29, 31, 29, 25, 23, 21, 25, 27, 27, 25, 23, 21, 23, 23, 23, 24, 26, 25, 22]
  knee: [49, 45, 41, 43, 37, 30, 25, 27, 25, 23, 23, 23, 21, 21, 25, 23, 22, 22, 21, 23, 22, 23, 23, 21]
  ankle: [51, 35, 31, 31, 29, 29, 27, 27, 25, 23, 22, 23, 22, 23, 22, 23, 25, 25, 25, 27, 23, 25, 27, 25]
