add_library(ciscal_solvers
  distortion/bernstein_distortion.cc
  optim/ceres_solve.cc
  distortion/distortion_correction.cc
  distortion/distortion_fit.cc
  registration/horn_registration.cc
  optim/loss_scale.cc
  optim/loss_slope.cc
  pivot/marker_conditioning.cc
  pivot/pivot_algebraic.cc
  uncertainty/pivot_algebraic_uncertainty.cc
  pivot/pivot_consensus.cc
  uncertainty/pivot_correlated_covariance.cc
  uncertainty/pivot_crlb.cc
  uncertainty/pivot_honest_uncertainty.cc
  estimators/pivot_joint.cc
  methods/pivot_methods.cc
  pivot/pivot_normal_equations.cc
  estimators/pivot_plus_rule.cc
  uncertainty/pivot_pose_metric.cc
  uncertainty/pose_metric_check.cc
  estimators/pivot_pose_refine.cc
  estimators/pivot_robust.cc
  estimators/pivot_sksurgery_ransac.cc
  pivot/pivot_sphere.cc
  pivot/pivot_types.cc
  pivot/pivot_uncertainty_types.cc
  registration/point_uncertainty.cc
  pivot/pose_quality.cc
  pivot/pose_spread.cc
  pivot/probe_geometry_average.cc
  pivot/probe_poses.cc
  pivot/recording_hygiene.cc
  pivot/refine_epilogue.cc
  optim/refine_options.cc
  registration/registration.cc
  registration/registration_error_theory.cc
  registration/registration_input.cc
  registration/registration_refine.cc
  optim/robust_loss.cc
  optim/schur_covariance.cc
  uncertainty/split_consistency.cc
  registration/svd_registration.cc
  uncertainty/tool_frame.cc
  uncertainty/tracker_error_model.cc
)
add_library(ciscal::solvers ALIAS ciscal_solvers)
set_target_properties(ciscal_solvers PROPERTIES EXPORT_NAME solvers)
target_link_libraries(ciscal_solvers
  PUBLIC ciscal_core Ceres::ceres
  PRIVATE glog::glog $<BUILD_INTERFACE:ciscal_warnings>)

# Point registration: the paired-point pipeline,
# leave-one-out residuals and the outlier rule, first-order TRE.
target_sources(ciscal_solvers PRIVATE
  registration/point_registration.cc
  registration/registration_leave_one_out.cc
  registration/registration_tre.cc
  registration/landmark_registration.cc)

# Multi-pivot recordings: pivot episodes, the joint solve
# of one tip and all posts, and the digitization pipeline.
target_sources(ciscal_solvers PRIVATE
  digitization/pivot_episodes.cc
  digitization/multi_pivot.cc
  digitization/multi_pivot_markers.cc
  digitization/landmark_digitization.cc)

# Spin calibration: the shaft axis and the tool-tip frame.
target_sources(ciscal_solvers PRIVATE
  spin/spin_types.cc
  spin/spin_axis_plus.cc
  spin/spin_axis.cc
  spin/tool_tip_frame.cc)
