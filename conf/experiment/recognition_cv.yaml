# @package _global_
# Grasp-type recognition cross-validation (dissertation 6.4.1): Table 2, Fig. 43 (per-type
# rates), Fig. 33 (3-D LPP embedding), confusion matrices, Table 3 (type mapping).
# One run evaluates every protocol x method listed under recognition (a loop), so its
# Table 2 is complete; a cell a method cannot fit is "not evaluable" with its reason and the
# other cells stay. Any glove dataset works (its layout gives channels, label kind, sessions):
#   taskgrasp run recognition_cv dataset.name=my_glove dataset.version=1.0.0 \
#       'recognition.protocols=[known_objects,unknown_sessions,session_transfer]' \
#       selection.enabled=true 'selection.outer=[known_objects,session_transfer]'
# A Hydra sweep over the same keys gives one child run per combination:
#   taskgrasp run recognition_cv --multirun 'recognition.protocols=[unknown_objects],[unknown_users]' \
#       'recognition.methods=[lpp_hausdorff],[lda_final_pose_knn]'
defaults:
  - /common
  - /tracking: local
  - /dataset: glove_trajectories
  - /protocol@protocols.known_objects: known_objects
  - /protocol@protocols.known_objects_kfold: known_objects_kfold
  - /protocol@protocols.unknown_objects: unknown_objects
  - /protocol@protocols.unknown_users: unknown_users
  - /protocol@protocols.unknown_sessions: unknown_sessions
  - /protocol@protocols.repeated_kfold: repeated_kfold
  - /classifier@methods.lpp_hausdorff: lpp_hausdorff
  - /classifier@methods.lpp_hausdorff_prep: lpp_hausdorff_prep
  - /classifier@methods.raw_hausdorff: raw_hausdorff
  - /classifier@methods.lda_final_pose_knn: lda_final_pose_knn
  - /classifier@methods.lda_final_pose: lda_final_pose
  - _self_
  - optional /profile/recognition_cv: ${profile}  # profile=quick: conf/profile/recognition_cv/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: recognition_cv
recognition:
  # known objects: the quick stratified 10-fold by default; 'known_objects' is the
  # dissertation's leave-one-trajectory-out (920 fits, about 25 min on 2 cores)
  protocols: [known_objects_kfold, unknown_objects, unknown_users]
  methods: [lpp_hausdorff, raw_hausdorff, lda_final_pose_knn, lda_final_pose]
  trajectory_method: lpp_hausdorff    # "our approach" column of Table 2
  baseline_method: lda_final_pose_knn # "LDA approach" column of Table 2
  label_column: null                  # null: the dataset's label kind (grasp_type / object)
  resample_hz: null                   # e.g. 100.0 for recorded data with irregular time stamps
  n_jobs: 2                           # folds in parallel
  embedding_per_class: 20             # trajectories per type drawn in Fig. 33
  figure_protocol: unknown_objects    # protocol of Fig. 43 and the confusion matrices
  exclude_channels: null              # channels left out of every fold: null | [names] |
                                      # flagged = those the whole-dataset screening flags
                                      # (label-free, every session: finds a channel pinned
                                      # in a test session only, which a training fold cannot)
# Directional session transfer (data with sessions): train on one session, test on another,
# every ordered pair.
protocols:
  session_transfer:
    name: session_transfer
    kind: directional
    group_by: session
    n_splits: 10
    n_repeats: 1
    description: train on one session, test on another (every ordered pair)
# Pipelines with channel screening (ChannelScreen: constant / stuck / two-level / session-pinned
# channels dropped, min-max scaling; fitted on training folds only) and the final pose by kNN.
methods:
  screen_raw_hausdorff:
    method: raw_hausdorff
    label: screening + Hausdorff kNN, sensors (trajectories)
    params: {screen: {scaling: minmax}, k: 5, metric: hausdorff}
  screen_lpp_hausdorff:
    method: lpp_hausdorff
    label: screening + LPP + Hausdorff kNN (trajectories)
    params: {screen: {scaling: minmax}, n_components: 3, n_neighbors_graph: 5, t: null,
             frame_stride: 1, k: 5, metric: hausdorff, graph: within_class, supervised: true}
  final_pose_knn:
    method: final_pose_knn
    label: kNN (final pose)
    params: {k: 5}
# The dissertation's published recognition rates (Table 2 and text of 6.4.1), by protocol.
# Shown only beside a protocol run as theirs (same kind and held-out group) on data labelled
# by grasp type; never beside session protocols or object labels.
published:
  known_objects: {trajectory: 0.96, final_pose: 0.94, kind: leave_one_group_out, group_by: trajectory}
  known_objects_kfold: {trajectory: 0.96, final_pose: 0.94, kind: repeated_stratified_kfold, group_by: null}
  unknown_objects: {trajectory: 0.85, final_pose: 0.74, kind: leave_one_group_out, group_by: object}
  unknown_users: {trajectory: 0.61, final_pose: null, kind: leave_one_group_out, group_by: subject}
report:
  history: true       # recognition_history: newest finished run per (dataset, protocol set)
selection:
  enabled: false      # nested CV over the pipeline's choices (several minutes on 2 cores)
  outer: [unknown_objects]  # one nested CV per listed protocol, e.g. [known_objects, session_transfer]
  inner_splits: 3
  dissertation: dissertation  # the candidate shown as the dissertation's configuration
  candidates:
    - {name: dissertation, method: lpp_hausdorff, params: {n_components: 3, k: 5, frame_stride: 3}}
    - {name: lpp_d5, method: lpp_hausdorff, params: {n_components: 5, k: 5, frame_stride: 3}}
    - {name: lpp_d3_prep, method: lpp_hausdorff, params: {preprocess: {reference: start}, n_components: 3, frame_stride: 3}}
    - {name: lpp_d3_binary_t, method: lpp_hausdorff, params: {t: .inf, n_components: 3, frame_stride: 3}}
    # mean-of-nearest distance instead of Hausdorff (no early break: about 10x slower to score);
    # add to the list to compare it:
    # - {name: lpp_d3_modified, method: lpp_hausdorff, params: {metric: modified_hausdorff, frame_stride: 3}}
    - {name: screen_lpp_d3, method: lpp_hausdorff, params: {screen: true, n_components: 3, frame_stride: 3}}
    - {name: screen_lpp_d5, method: lpp_hausdorff, params: {screen: true, n_components: 5, frame_stride: 3}}
    - {name: screen_lpp_d8, method: lpp_hausdorff, params: {screen: true, n_components: 8, frame_stride: 3}}
    - {name: raw_hausdorff, method: raw_hausdorff, params: {}}
    - {name: screen_raw_hausdorff, method: raw_hausdorff, params: {screen: true}}
    - {name: screen_std_raw_hausdorff, method: raw_hausdorff, params: {screen: {scaling: standard}}}
    - {name: screen_final_pose_knn, method: final_pose_knn, params: {screen: true}}
    - {name: lda_final_pose, method: lda_final_pose, params: {}}
    - {name: screen_lda_final_pose_knn, method: lda_final_pose_knn, params: {screen: true}}
