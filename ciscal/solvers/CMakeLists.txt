# One static library per concept folder, linked in the order of the layer
# table (docs/architecture.md), so that a program builds only the folders it
# uses (pa1_app: optim, registration, distortion, pivot); ciscal::solvers is
# all of them.
function(ciscal_solvers_library folder)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;DEPENDS")
  set(target ciscal_solvers_${folder})
  add_library(${target} ${arg_SOURCES})
  add_library(ciscal::solvers_${folder} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME solvers_${folder})
  target_link_libraries(${target}
    PUBLIC ciscal_core Ceres::ceres ${arg_DEPENDS}
    PRIVATE glog::glog $<BUILD_INTERFACE:ciscal_warnings>)
endfunction()

# optim: the Ceres solve, robust losses and their scale, Schur covariances.
ciscal_solvers_library(optim
  SOURCES
    optim/ceres_solve.cc
    optim/loss_scale.cc
    optim/loss_slope.cc
    optim/refine_options.cc
    optim/robust_loss.cc
    optim/schur_covariance.cc
)

# registration: point-set registration, its refinement, error theory and TRE.
ciscal_solvers_library(registration
  SOURCES
    registration/horn_registration.cc
    registration/landmark_registration.cc
    registration/point_registration.cc
    registration/point_uncertainty.cc
    registration/registration.cc
    registration/registration_error_theory.cc
    registration/registration_input.cc
    registration/registration_leave_one_out.cc
    registration/registration_refine.cc
    registration/registration_tre.cc
    registration/svd_registration.cc
  DEPENDS ciscal_solvers_optim
)

# distortion: the Bernstein polynomial EM distortion fit and correction.
ciscal_solvers_library(distortion
  SOURCES
    distortion/bernstein_distortion.cc
    distortion/distortion_correction.cc
    distortion/distortion_fit.cc
)

# pivot: the model, closed forms, probe poses, consensus, recording quality.
ciscal_solvers_library(pivot
  SOURCES
    pivot/marker_conditioning.cc
    pivot/pivot_algebraic.cc
    pivot/pivot_consensus.cc
    pivot/pivot_normal_equations.cc
    pivot/pivot_sphere.cc
    pivot/pivot_types.cc
    pivot/pivot_uncertainty_types.cc
    pivot/pose_quality.cc
    pivot/pose_spread.cc
    pivot/probe_geometry_average.cc
    pivot/probe_poses.cc
    pivot/recording_hygiene.cc
    pivot/refine_epilogue.cc
  DEPENDS ciscal_solvers_optim ciscal_solvers_registration
)

# uncertainty: a pivot estimate's covariances, the tracker error field.
ciscal_solvers_library(uncertainty
  SOURCES
    uncertainty/pivot_algebraic_uncertainty.cc
    uncertainty/pivot_correlated_covariance.cc
    uncertainty/pivot_crlb.cc
    uncertainty/pivot_honest_uncertainty.cc
    uncertainty/pivot_pose_metric.cc
    uncertainty/pose_metric_check.cc
    uncertainty/split_consistency.cc
    uncertainty/tool_frame.cc
    uncertainty/tracker_error_model.cc
  DEPENDS ciscal_solvers_pivot
)

# estimators: Ceres refinements, the robust estimator, the peers' rules.
ciscal_solvers_library(estimators
  SOURCES
    estimators/pivot_joint.cc
    estimators/pivot_plus_rule.cc
    estimators/pivot_pose_refine.cc
    estimators/pivot_robust.cc
    estimators/pivot_sksurgery_ransac.cc
  DEPENDS ciscal_solvers_uncertainty
)

# methods: the registry of pivot methods.
ciscal_solvers_library(methods
  SOURCES
    methods/pivot_methods.cc
  DEPENDS ciscal_solvers_estimators
)

# spin: spin calibration: the shaft axis and the tool-tip frame.
ciscal_solvers_library(spin
  SOURCES
    spin/spin_axis.cc
    spin/spin_axis_plus.cc
    spin/spin_types.cc
    spin/tool_tip_frame.cc
  DEPENDS ciscal_solvers_uncertainty
)

# digitization: landmark digitizing, episodes, one tip and many posts.
ciscal_solvers_library(digitization
  SOURCES
    digitization/landmark_digitization.cc
    digitization/multi_pivot.cc
    digitization/multi_pivot_markers.cc
    digitization/pivot_episodes.cc
  DEPENDS ciscal_solvers_methods
)

set(ciscal_solvers_folders
  ciscal_solvers_optim ciscal_solvers_registration ciscal_solvers_distortion
  ciscal_solvers_pivot ciscal_solvers_uncertainty ciscal_solvers_estimators
  ciscal_solvers_methods ciscal_solvers_spin ciscal_solvers_digitization
  PARENT_SCOPE)
add_library(ciscal_solvers INTERFACE)
add_library(ciscal::solvers ALIAS ciscal_solvers)
set_target_properties(ciscal_solvers PROPERTIES EXPORT_NAME solvers)
target_link_libraries(ciscal_solvers INTERFACE
  ciscal_solvers_optim
  ciscal_solvers_registration
  ciscal_solvers_distortion
  ciscal_solvers_pivot
  ciscal_solvers_uncertainty
  ciscal_solvers_estimators
  ciscal_solvers_methods
  ciscal_solvers_spin
  ciscal_solvers_digitization)
