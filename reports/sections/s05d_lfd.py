"""Report section: force + motion learning from demonstration (dissertation 3.1.3, Fig. 9)."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="force_motion_lfd",
        title="Force + motion learning from demonstration: GMM and GMR (simulated pick and place)",
        text=(
            "A K = 4 Gaussian mixture (eqs. 3.2-3.4, fitted by EM with scikit-learn; the best of "
            "a time-sliced and k-means initialisations by likelihood) over (time, x, height z, "
            "grip force) of SIMULATED pick-and-place demonstrations, and Gaussian mixture "
            "regression (the mixture's exact conditional given time) of the expected motion "
            "and grip force with its +-2 sd band, as in the dissertation's Fig. 9. The "
            "demonstrations are pybullet runs of the compliant demonstrator lifting a mug off "
            "the table, carrying it 12-16 cm and setting it down (motion and the hand's load "
            "from the physics); the grip force is a documented model on top (two-finger pinch, "
            "friction 0.6, 40 % safety margin over the slip limit, ramped up while grasping and "
            "down while releasing, taskgrasp/tasks/pick_place.py). They are not the "
            "dissertation's camera-measured fingertip forces (its eq. 3.1 GLS estimator is "
            "implemented and tested in taskgrasp/tasks/lfd.py but has no fingernail images to "
            "run on here). The component table puts each component's majority ground-truth "
            "stage beside the stage its time order would suggest; stage_agreement is the "
            "fraction of records whose most responsible component matches its true stage in "
            "time order. The dissertation chooses K = 4 'so that the components naturally "
            "represent ... grasp, lift, place and release' (qualitative, 3 trials of a red "
            "pepper); it reports no numbers."
        ),
        tables=(
            (
                "tables/gmm_components.csv",
                "GMM components (simulated): weight, means and sds, majority true stage, purity",
            ),
            ("tables/gmr_profile.csv", "GMR mean and sd over time (simulated)"),
        ),  # fmt: skip
        figures=(
            (
                "figures/gmm_gmr.png",
                "Demonstrations (grey), GMM components (2-sd ellipses) and GMR mean +-2 sd "
                "(SIMULATED)",
            ),
        ),  # fmt: skip
        metrics=(
            ("demonstrations", "pick-and-place demonstrations"),
            ("stage_agreement", "records whose component matches the true stage"),
            ("gmr_rms_grip", "RMS of GMR grip force vs the demonstrations (N)"),
            ("gmr_rms_z", "RMS of GMR height vs the demonstrations (m)"),
        ),
    ),
)
