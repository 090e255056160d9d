add_library(ciscal_solvers
  bernstein_distortion.cc
  ceres_solve.cc
  distortion_correction.cc
  distortion_fit.cc
  horn_registration.cc
  pivot_algebraic.cc
  pivot_algebraic_uncertainty.cc
  pivot_crlb.cc
  pivot_joint.cc
  pivot_methods.cc
  pivot_pose_refine.cc
  pivot_sphere.cc
  pivot_types.cc
  point_uncertainty.cc
  pose_quality.cc
  probe_geometry_average.cc
  probe_poses.cc
  refine_options.cc
  registration.cc
  registration_error_theory.cc
  registration_input.cc
  registration_refine.cc
  robust_loss.cc
  svd_registration.cc
)
add_library(ciscal::solvers ALIAS ciscal_solvers)
set_target_properties(ciscal_solvers PROPERTIES EXPORT_NAME solvers)
target_link_libraries(ciscal_solvers
  PUBLIC ciscal_core Ceres::ceres
  PRIVATE $<BUILD_INTERFACE:ciscal_warnings>)
