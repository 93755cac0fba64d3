"""Report section of issue 4 (objects part): the object library and thumb-placement labels."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="object_library",
        title="Object library and thumb-placement labels",
        text=(
            "The dissertation's Table 4 objects (19 distinct: the table lists Bucket twice), "
            "the task tools and the five robustness primitives (section 6.4.4), as watertight "
            "meshes built procedurally by taskgrasp from stated dimensions: SYNTHETIC models, "
            "not the dissertation's. Masses are the published YCB masses where YCB has the "
            "object, otherwise density x volume with an assumed density (column mass_source). "
            "Everything is in the object frame (COM origin, principal axes, moments increasing "
            "x, y, z). Thumb labels (section 6.3.2, Fig. 40: a colour per allowed thumb "
            "direction, red x, green y, blue z; 161 labels on the tote tool's handle) are "
            "authored by taskgrasp, not painted by the dissertation's participants; the black "
            "star is the single demonstrated thumb pose."
        ),
        tables=(
            ("tables/object_set.csv", "Object set (Table 4 numbering; synthetic meshes)"),
            ("tables/thumb_label_counts.csv", "Thumb labels per object and direction"),
            (
                "tables/dissertation_comparison.csv",
                "Published numbers of the dissertation beside taskgrasp's",
            ),
        ),
        figures=(
            ("figures/gallery.png", "The object library (procedural meshes)"),
            ("figures/labels_tote_tool.png", "Tote tool: 161 handle labels (cf. Fig. 40)"),
            ("figures/labels_mug.png", "Mug: handle and body labels"),
            ("figures/labels_hammer.png", "Hammer: handle labels"),
        ),
        metrics=(
            ("objects", "objects"),
            ("labels", "labelled thumb placements"),
            ("tote_handle_labels", "labels on the tote handle (dissertation: 161)"),
        ),
    ),
)
