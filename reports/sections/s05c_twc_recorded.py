"""Report section: recorded (or synthesised) F/T task wrenches beside simulated ones."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="twc_recorded_comparison",
        title="Sensor-recorded vs simulated task wrenches (Figs. 13-14 style)",
        text=(
            "One task's wrench cluster from a force/torque sensor recording, imported with "
            "taskgrasp.tasks.ft_import (units scaled, wrench moved from the sensor frame to the "
            "tool's COM in the tool frame, the weight separated with the tool mass and "
            "orientation), beside the SIMULATED twc dataset for the same task. The columns "
            "recorded_source and simulated_source say what each side is. In the default run "
            "the 'recorded' side is a SYNTHETIC recording: a quasi-static screwdriving model "
            "with sensor noise, written as a sensor CSV (data/synthesised_ft_recording/, "
            "provenance source synthetic). It is NOT a real sensor recording and NOT the "
            "dissertation's tool-sensor measurements; it only exercises the import and the "
            "comparison. Each panel plots quantiles of the recording against the simulated "
            "ones (same distribution = on the red line y = x), as the dissertation's Figs. "
            "13-14 do for Fx, Fy, Fz, with the two-sample Kolmogorov-Smirnov distance D "
            "(0 = identical, 1 = disjoint; p-values assume independent samples, which 100 Hz "
            "records are not) and qq_r, the correlation of the matched quantiles (1 = points "
            "on a straight line = the same shape up to location and scale). The dissertation "
            "gives no statistic; it reads its Q-Q points (its own sensor tool vs its haptic "
            "simulation, screwdriver and knife) as 'roughly on a straight line except for a "
            "few outliers', with shifts in location and scale."
        ),
        tables=(
            (
                "tables/twc_comparison.csv",
                "Per component: mean and sd of each side, Q-Q correlation, KS D, Wasserstein "
                "distance "
                "(sources in the *_source columns)",
            ),
        ),  # fmt: skip
        figures=(
            (
                "figures/qq_recorded_vs_simulated.png",
                "Q-Q of the recording (SYNTHETIC by default) against SIMULATED wrenches",
            ),
            ("figures/force_traces.png", "Disturbance force of one trial of each side, tool frame"),
        ),  # fmt: skip
        metrics=(
            ("max_ks_force", "largest KS D over Fx, Fy, Fz"),
            ("max_ks_torque", "largest KS D over Tx, Ty, Tz"),
            ("min_qq_r_force", "smallest Q-Q correlation over Fx, Fy, Fz"),
            ("records_recorded", "records on the recorded side"),
        ),
    ),
)
