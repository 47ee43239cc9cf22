# CrowdNav++'s published ORCA-robot test (trained_models/ORCA_no_rand of
# Shuijing725/CrowdNav_Prediction_AttnGraph: success 0.69, collision 0.29,
# navigation time 14.77 s on 500 tests). Its log says the humans' attributes
# were randomised; the folder's config.py turns random_goal_changing off
# ("no_rand"). So: circle20's world without the 5 s goal changes
# (docs/crowd.md, "Baselines").
#   qplan eval configs/crowd/fidelity-circle20-orca.yaml --episodes 500 --seed S
base: circle20-orca.yaml
environment:
  humans:
    goal_change_chance: 0
