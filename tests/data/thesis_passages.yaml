# The thesis's sentences that README.md, docs/*.md and the report (biped_cli/report/) quote,
# copied from its text (shared/thesis/thesis.txt), under the section each stands in.
# tests/test_thesis_quotes.py checks every quotation of ours against these, and these against
# the thesis text itself wherever it is reachable (CI: ../shared beside the clone). A new
# quotation of the thesis needs its sentence here.
"4.3.1":
  - "reaching the object using the Reinforcement learning algorithm (forgetting mechanism
    incorporation in traditional Q-learning) which follows the optimal policy to reach the
    object (in this case soccer ball)."
"8.1":
  - "Step 8: 1. Involves the movement of the bipedal near to the soccer ball"
  - "2. Kick it in any direction (if possible)"
"9.1.1":
  - "in each episode incorporates the forgetting mechanism."
  - "Figure 9.7 Case III - Reaches the Goal State in 8 Iterations"
"9.3.3":
  - "This, in turn, increases the execution time which results in the approximately same time
    for the execution phase as the learning phase."
"10.1":
  - "If the object is present then the bipedal calculates the distance in terms of cartesian
    coordinates and then walks according to the trained trajectory from the previous step, and
    then walks near to the identified object i.e. soccer ball in this case to kick it."
  - "The object localization step is being performed in current work and is observed at
    regular interval of time to avoid a collision as soon as bipedal reaches the ball it stops
    to adjust the ankle and other angles to kick the ball."
