"""Report sections of issue 4 (contact simulation): grasp renders and the simulator benchmark."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="grasp_renders",
        title="Simulated grasps: Barrett, Shadow and parallel jaw on the mug and the hammer",
        text=(
            "SIMULATED grasps made by taskgrasp's headless contact simulator (pybullet DIRECT, "
            "a kinematic GraspIt!-style autograsp: each finger closes toward its limit until "
            "contact; Barrett fingers follow the 1:3 proximal:distal coupling and break away "
            "after proximal contact; the Shadow hand closes along eigengrasp 1, joint by joint; "
            "the jaw pads close on their own; fingers also stop on the hand's own links). For "
            "each hand and object, random palm poses are moved to contact, closed, and scored "
            "by the L1 epsilon quality (mu 0.9, 8-edge "
            "pyramids as in section 6.4.2); the best force-closure grasp is drawn. This is a "
            "random search for a figure, not the dissertation's planner, and the objects are "
            "taskgrasp's procedural meshes (not the dissertation's models); compare Fig. 45 for "
            "the dissertation's top grasps. Red: contact points and inward normals."
        ),
        tables=(("tables/chosen_grasps.csv", "The drawn grasps (simulated)"),),
        figures=(
            ("figures/grasp_barrett.png", "Barrett BH8-280 on the mug and the hammer"),
            ("figures/grasp_shadow.png", "Shadow hand on the mug and the hammer"),
            ("figures/grasp_parallel_jaw.png", "Parallel jaw on the mug and the hammer"),
        ),
        metrics=(
            ("epsilon_barrett_mug", "epsilon, Barrett on the mug"),
            ("epsilon_barrett_hammer", "epsilon, Barrett on the hammer"),
            ("epsilon_shadow_mug", "epsilon, Shadow on the mug"),
            ("epsilon_shadow_hammer", "epsilon, Shadow on the hammer"),
        ),
    ),
    Section(
        experiment="benchmark_sim",
        title="Benchmark: candidate grasps evaluated per second",
        text=(
            "One candidate = wrist pose -> autograsp -> contacts -> L1 epsilon. Wrist poses are "
            "random palm poses moved to contact beforehand (approach, timed separately). "
            "rate_1proc is one process (= per core); rate_2proc two worker processes, each with "
            "its own pybullet client; autograsp_share is the part of a candidate spent closing "
            "the hand (the rest is the wrench-space hull of the contacts, the peer in the same "
            "run). Goal: >= 300 Barrett candidates/s per core on primitive objects. The "
            "dissertation publishes no simulator timings; its tote-tool search evaluated "
            "40,250 candidates (section 6.3.2), shown at our rate. Objects scan_* are scanned "
            "meshes (OCRTOC convex decompositions), benchmarked where ../shared/meshes is "
            "present. The profile splits one candidate (the same poses, evaluated once more "
            "with perf_counter accumulators) into pybullet calls, contact extraction, "
            "primitive wrenches, the wrench-space hull, metrics and the rest (Python), with "
            "the pybullet round trips per candidate (pybullet_calls). Timings are from a "
            "shared 2-core machine and are noisy."
        ),
        tables=(
            ("tables/candidates_per_second.csv", "Candidates per second (simulated grasps)"),
            ("tables/candidate_profile_by_hand.csv", "Profile of one candidate, per hand"),
            ("tables/candidate_profile.csv", "Profile of one candidate, per hand and object"),
            ("tables/dissertation_context.csv", "The dissertation's search size at our rate"),
        ),
        metrics=(
            (
                "barrett_primitive_rate_per_core_min",
                "Barrett on primitives, candidates/s/core (min)",
            ),
            ("barrett_primitive_rate_per_core_mean", "Barrett on primitives, candidates/s/core"),
            ("shadow_rate_per_core_mean", "Shadow, candidates/s/core"),
            ("barrett_autograsp_ms_mean", "Barrett autograsp, ms"),
            ("speedup_min", "2 workers / 1 (min)"),
        ),
    ),
)
