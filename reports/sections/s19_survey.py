"""Report section of issue 19: the human preference survey (dissertation Figs. 46-47)."""

from __future__ import annotations

from reports.sections import Section

_COHORTS = (("null_control", "no preference"), ("planted", "planted preference 70 / 30 %"))

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="survey_analysis",
        title="Preference survey: blinded grasp pairs (dissertation Figs. 46-47)",
        text=(
            "The instrument of the dissertation's survey (6.4.2): `taskgrasp survey build` "
            "renders each object's best grasp of both planners the same way (colours, "
            "camera, light, random ids; the key to the planners kept in a separate dataset), "
            "`taskgrasp survey serve` shows them to participants in a random order and random "
            "positions and stores every choice, and this experiment analyses an export: per "
            "hand and planner the % of shown grasps selected (Wilson 95 % intervals, which "
            "treat answers as independent), per object as bars, a paired Wilcoxon test of "
            "each participant's selection rates, Fleiss' kappa and the rate by display "
            "position. The dissertation's 13 people chose 92.31 % vs 5.77 % (Barrett) and "
            "85.77 % vs 10.38 % (Shadow), shown in the dissertation_pct column. THE MAIN "
            "JOB HAS NO PEOPLE: its responses are SYNTHETIC scripted raters who take the "
            "survey through the web application (consent, CSRF tokens, pages, database) and "
            "select each grasp with a fixed probability per planner: a null control (50 / 50: "
            "the paired test should find a difference no more often than its 5 % level, kappa "
            "near 0; the Shadow has only the few default Shadow objects, so its rates are "
            "noisy) and a planted preference (70 / 30: the analysis must recover it). Grasp "
            "ids and positions are new in every run, so the null rates vary from run to run. "
            "They test the instrument and say nothing about which grasps people prefer; the "
            "grasps are SIMULATED (planner_comparison's "
            "best grasps). Run `taskgrasp run survey_analysis survey.responses=REF` on an "
            "export of people's answers for the real comparison."
        ),
        tables=tuple(
            (f"tables/{name}_{table}.csv", f"{caption} ({what}; SYNTHETIC raters)")
            for name, what in _COHORTS
            for table, caption in (
                ("rates", "Selected % per hand and planner, beside the dissertation"),
                ("paired_test", "Paired Wilcoxon test per participant"),
                ("agreement", "Fleiss' kappa"),
                ("position_rates", "Selected % by display position"),
            )
        ),
        figures=tuple(
            (f"figures/{name}_selection_rates.png", f"Figs. 46-47 style: {what} (SYNTHETIC)")
            for name, what in _COHORTS
        ),
        metrics=(
            ("null_control_barrett_first_pct", "null control, Barrett, thumb planner % (50 set)"),
            ("null_control_barrett_p_value", "null control, Barrett, paired test p"),
            ("planted_barrett_first_pct", "planted, Barrett, thumb planner % (70 set)"),
            ("planted_barrett_second_pct", "planted, Barrett, annealing % (30 set)"),
            ("planted_barrett_p_value", "planted, Barrett, paired test p"),
            ("planted_shadow_first_pct", "planted, Shadow, thumb planner % (70 set)"),
            ("planted_shadow_second_pct", "planted, Shadow, annealing % (30 set)"),
            ("planted_shadow_p_value", "planted, Shadow, paired test p"),
        ),
    ),
)
