"""The human preference survey (issue #19; dissertation 6.4.2, Figs. 46-47): a small web
application that shows each participant, page by page (one page per object x hand), the grasps
of two planners in a random order and rendered identically, records which grasps they would
want a robot to use (any number, or none) in a database, and exports the responses; the
``survey_key`` that names the planner behind each grasp is never read while serving."""
