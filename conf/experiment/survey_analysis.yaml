# @package _global_
# Preference survey analysis (issue #19, dissertation 6.4.2, Figs. 46-47): per hand and planner
# the share of shown grasps selected (Wilson 95 % CIs), per object as bar charts, a paired
# Wilcoxon test between the planners per participant, Fleiss' kappa and a position-bias check.
# survey.responses = a survey_responses version (`taskgrasp survey export`) analyses people's
# answers. null (the main job's default) = scripted raters: a survey is built from the newest
# `survey.grasps` version (planner_comparison publishes it) and every cohort below takes it
# through the web application; their exports are SYNTHETIC (a null control with no
# preference, and a planted preference the analysis must recover), never people's answers.
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/survey_analysis: ${profile}  # profile=quick: conf/profile/survey_analysis/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: survey_analysis
survey:
  responses: null              # e.g. survey_responses@1.0.0 (people's answers); null = scripted
  first: thumb_refine          # the planner compared first (the dissertation's "ours")
  second: graspit_sa           # ... and second (GraspIt!-style annealing)
  grasps: comparison_grasps    # scripted: the grasps version the survey is built from (newest)
  per_planner: 1               # scripted: grasps per planner and page (the dissertation: 1)
  participants: 13             # scripted: raters per cohort (the dissertation had 13 people)
  # scripted cohorts: probability that a rater selects a grasp of `first` / `second`
  cohorts:
    null_control: {p_first: 0.5, p_second: 0.5}
    planted: {p_first: 0.7, p_second: 0.3}
