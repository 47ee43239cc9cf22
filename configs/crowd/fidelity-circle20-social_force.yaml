# CrowdNav++'s published social-force-robot test (trained_models/SF_no_rand
# of Shuijing725/CrowdNav_Prediction_AttnGraph: success 0.34, collision 0.64,
# navigation time 19.95 s on 500 tests). Its log says "Not randomize human's
# radius and preferred speed" (config.py humans.radius 0.3, v_pref 1) and the
# folder's config.py turns random_goal_changing off. So: circle20's world
# with fixed humans and without the 5 s goal changes (docs/crowd.md,
# "Baselines").
#   qplan eval configs/crowd/fidelity-circle20-social_force.yaml --episodes 500 --seed S
base: circle20-social_force.yaml
environment:
  humans:
    radius_min: 0.3
    radius_max: 0.3
    speed_min: 1
    speed_max: 1
    goal_change_chance: 0
