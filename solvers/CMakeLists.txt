add_library(ciscal_solvers
  bernstein_distortion.cc
  ceres_solve.cc
  distortion_correction.cc
  distortion_fit.cc
  horn_registration.cc
  loss_scale.cc
  loss_slope.cc
  marker_conditioning.cc
  pivot_algebraic.cc
  pivot_algebraic_uncertainty.cc
  pivot_consensus.cc
  pivot_correlated_covariance.cc
  pivot_crlb.cc
  pivot_honest_uncertainty.cc
  pivot_joint.cc
  pivot_methods.cc
  pivot_normal_equations.cc
  pivot_plus_rule.cc
  pivot_pose_metric.cc
  pose_metric_check.cc
  pivot_pose_refine.cc
  pivot_robust.cc
  pivot_sksurgery_ransac.cc
  pivot_sphere.cc
  pivot_types.cc
  point_uncertainty.cc
  pose_quality.cc
  pose_spread.cc
  probe_geometry_average.cc
  probe_poses.cc
  recording_hygiene.cc
  refine_epilogue.cc
  refine_options.cc
  registration.cc
  registration_error_theory.cc
  registration_input.cc
  registration_refine.cc
  robust_loss.cc
  schur_covariance.cc
  split_consistency.cc
  svd_registration.cc
  tool_frame.cc
  tracker_error_model.cc
)
add_library(ciscal::solvers ALIAS ciscal_solvers)
set_target_properties(ciscal_solvers PROPERTIES EXPORT_NAME solvers)
target_link_libraries(ciscal_solvers
  PUBLIC ciscal_core Ceres::ceres
  PRIVATE glog::glog $<BUILD_INTERFACE:ciscal_warnings>)

# Point registration (issue 13, register_app): the paired-point pipeline,
# leave-one-out residuals and the outlier rule, first-order TRE.
target_sources(ciscal_solvers PRIVATE
  point_registration.cc
  registration_leave_one_out.cc
  registration_tre.cc
  landmark_registration.cc)

# Multi-pivot recordings (issue 13 part 1): pivot episodes, the joint solve
# of one tip and all posts, and the digitization pipeline.
target_sources(ciscal_solvers PRIVATE
  pivot_episodes.cc
  multi_pivot.cc
  multi_pivot_markers.cc
  landmark_digitization.cc)

# Spin calibration (issue 13 part 3): the shaft axis and the tool-tip frame.
target_sources(ciscal_solvers PRIVATE
  spin_types.cc
  spin_axis_plus.cc
  spin_axis.cc
  tool_tip_frame.cc)
