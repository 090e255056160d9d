#include "ciscal/sim/synthetic.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "ciscal/sim/random.h"

namespace ciscal {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

double Uniform(double lo, double hi, Rng* rng) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

Vec3 RandomUnitVector(Rng* rng) {
  std::normal_distribution<double> normal;
  Vec3 v;
  do {
    v = DrawZyx([&] { return normal(*rng); });
  } while (v.norm() < 1e-9);
  return v.normalized();
}

// Points on the corners of an axis-aligned cube [0, edge]^3.
PointCloud CubeCorners(double edge) {
  Eigen::Matrix3Xd points(3, 8);
  for (int i = 0; i < 8; ++i) {
    points.col(i) = Vec3((i >> 2) & 1, (i >> 1) & 1, i & 1) * edge;
  }
  return PointCloud(std::move(points));
}

// A 3x3x3 grid on [0, edge]^3.
PointCloud Grid27(double edge) {
  Eigen::Matrix3Xd points(3, 27);
  for (int i = 0; i < 27; ++i) {
    points.col(i) = Vec3(i / 9, (i / 3) % 3, i % 3) * (edge / 2);
  }
  return PointCloud(std::move(points));
}

// A rotation tilted about a random horizontal axis and spun about z, each
// uniform in +-max_angle_deg.
Eigen::Matrix3d PivotRotation(double max_angle_deg, Rng* rng) {
  const double a = max_angle_deg * kDegToRad;
  const double heading = Uniform(0.0, 2.0 * M_PI, rng);
  const Vec3 tilt_axis(std::cos(heading), std::sin(heading), 0.0);
  // Spin before tilt, as gcc drew the two factors of one product.
  const double spin = Uniform(-a, a, rng);
  const double tilt = Uniform(-a, a, rng);
  return (Eigen::AngleAxisd(tilt, tilt_axis) *
          Eigen::AngleAxisd(spin, Vec3::UnitZ()))
      .toRotationMatrix();
}

// A pose turned by up to max_angle about a random axis; axis and angle are
// drawn after the translation, in gcc's order for the nested expression the
// committed data came from.
Rigid3 TiltedPose(double max_angle, const Vec3& translation, Rng* rng) {
  const Vec3 axis = RandomUnitVector(rng);
  const double angle = Uniform(-max_angle, max_angle, rng);
  return MakeRigid(Eigen::AngleAxisd(angle, axis).toRotationMatrix(),
                   translation);
}

}  // namespace

Eigen::Matrix3d RandomRotation(Rng* rng) {
  std::normal_distribution<double> normal;
  // z, y, x, then w (gcc's argument order; see DrawZyx).
  const Vec3 xyz = DrawZyx([&] { return normal(*rng); });
  const double w = normal(*rng);
  return Eigen::Quaterniond(w, xyz.x(), xyz.y(), xyz.z())
      .normalized()
      .toRotationMatrix();
}

Rigid3 RandomRigid(double translation_range_mm, Rng* rng) {
  const double r = translation_range_mm;
  const Vec3 translation = DrawZyx([&] { return Uniform(-r, r, rng); });
  return MakeRigid(RandomRotation(rng), translation);
}

PointCloud RandomPoints(int num_points, double half_size_mm, Rng* rng) {
  Eigen::Matrix3Xd points(3, num_points);
  for (int i = 0; i < num_points; ++i) {
    for (int k = 0; k < 3; ++k) {
      points(k, i) = Uniform(-half_size_mm, half_size_mm, rng);
    }
  }
  return PointCloud(std::move(points));
}

PointCloud AddNoise(const PointCloud& cloud, double sigma_mm, Rng* rng) {
  if (sigma_mm <= 0.0) return cloud;
  std::normal_distribution<double> normal(0.0, sigma_mm);
  Eigen::Matrix3Xd points = cloud.points();
  for (int i = 0; i < points.size(); ++i) points.data()[i] += normal(*rng);
  return PointCloud(std::move(points));
}

Vec3 CombinedSigma(double sigma_mm, const MarkerNoiseModel& model) {
  return (Vec3::Constant(sigma_mm * sigma_mm) + model.axis_sigma_mm.cwiseAbs2())
      .cwiseSqrt();
}

PointCloud MeasureMarkers(const PointCloud& truth, double sigma_mm,
                          const MarkerNoiseModel& model,
                          const PolynomialDistortion* distortion, Rng* rng,
                          int* num_glitches) {
  Eigen::Matrix3Xd points = distortion != nullptr && !distortion->empty()
                                ? distortion->Apply(truth).points()
                                : truth.points();
  if (model.axis_sigma_mm.isZero()) {
    // The isotropic path draws exactly as AddNoise always has.
    points = AddNoise(PointCloud(std::move(points)), sigma_mm, rng).points();
  } else {
    const Vec3 sigma = CombinedSigma(sigma_mm, model);
    std::normal_distribution<double> normal;
    for (int i = 0; i < points.cols(); ++i) {
      for (int a = 0; a < 3; ++a) points(a, i) += sigma[a] * normal(*rng);
    }
  }
  if (model.glitch_fraction > 0.0) {
    std::bernoulli_distribution glitch(model.glitch_fraction);
    for (int i = 0; i < points.cols(); ++i) {
      if (!glitch(*rng)) continue;
      const double size =
          Uniform(model.glitch_min_mm, model.glitch_max_mm, rng);
      points.col(i) += RandomUnitVector(rng) * size;
      if (num_glitches != nullptr) ++*num_glitches;
    }
  }
  return PointCloud(std::move(points));
}

SyntheticPivot GeneratePivotRecording(const PivotScenario& scenario, Rng* rng) {
  CHECK_GE(scenario.num_markers, 3);
  CHECK_GE(scenario.num_frames, 1);
  SyntheticPivot recording;
  recording.post = scenario.post;
  recording.geometry =
      RandomPoints(scenario.num_markers, scenario.marker_half_size_mm, rng);
  recording.tip = Vec3(0.0, 0.0, -scenario.tip_offset_mm);

  // Choose the slipped frames exactly: round(fraction * frames) of them.
  const int num_outliers = static_cast<int>(
      std::lround(scenario.outlier_fraction * scenario.num_frames));
  std::vector<int> order(scenario.num_frames);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), *rng);
  recording.outlier_frames.assign(order.begin(), order.begin() + num_outliers);
  std::sort(recording.outlier_frames.begin(), recording.outlier_frames.end());
  if (scenario.noise.distortion != 0.0) {
    recording.distortion = RandomFieldDistortion(
        scenario.noise.distortion, scenario.noise.distortion_scale_mm,
        scenario.post, rng);
  }

  for (int k = 0; k < scenario.num_frames; ++k) {
    Vec3 contact = scenario.post;
    if (std::binary_search(recording.outlier_frames.begin(),
                           recording.outlier_frames.end(), k)) {
      const double size =
          Uniform(scenario.slip_min_mm, scenario.slip_max_mm, rng);
      contact += RandomUnitVector(rng) * size;
    }
    // The pose that puts the tip on the contact point: R t + x = contact.
    const Eigen::Matrix3d rotation =
        PivotRotation(scenario.pivot_angle_deg, rng);
    const Rigid3 pose = MakeRigid(rotation, contact - rotation * recording.tip);
    recording.poses.push_back(pose);
    recording.frames.push_back(MeasureMarkers(
        recording.geometry.Transformed(pose), scenario.noise_sigma_mm,
        scenario.noise, &recording.distortion, rng, &recording.num_glitches));
  }
  return recording;
}

RegistrationProblem GenerateRegistrationProblem(
    const RegistrationScenario& scenario, Rng* rng) {
  CHECK_GE(scenario.num_points, 3);
  RegistrationProblem problem;
  problem.model = RandomPoints(scenario.num_points, scenario.half_size_mm, rng);
  problem.truth = RandomRigid(scenario.translation_range_mm, rng);
  problem.target = problem.model.Centroid() +
                   scenario.target_distance_mm * RandomUnitVector(rng);
  PolynomialDistortion distortion;
  if (scenario.noise.distortion != 0.0) {
    distortion = RandomFieldDistortion(
        scenario.noise.distortion, scenario.noise.distortion_scale_mm,
        problem.truth * problem.model.Centroid(), rng);
  }
  problem.measured =
      MeasureMarkers(problem.model.Transformed(problem.truth),
                     scenario.noise_sigma_mm, scenario.noise, &distortion, rng);
  return problem;
}

Pa1Dataset GeneratePa1Dataset(const Pa1Scenario& scenario, Rng* rng) {
  Pa1Dataset data;
  // The course's calibration body: EM base markers on a 150 mm cube, the
  // object's optical markers on a 250 mm cube, a 27-point EM grid.
  data.calbody.em_base_optical = CubeCorners(150.0);
  data.calbody.object_optical = CubeCorners(250.0);
  data.calbody.object_em = Grid27(250.0);

  // EM base about 1.5 m in front of the optical tracker.
  const auto em_base_pose = [rng]() {
    const Vec3 offset = DrawZyx([&] { return Uniform(-20, 20, rng); });
    return TiltedPose(0.05, offset + Vec3(0, 0, -1500.0), rng);
  };
  const double opt_noise = scenario.optical_noise_mm;
  for (int k = 0; k < scenario.num_cal_frames; ++k) {
    const Rigid3 f_d = em_base_pose();
    // Calibration object pose in EM base coordinates.
    const Rigid3 object_in_base =
        TiltedPose(0.3, DrawZyx([&] { return Uniform(150, 250, rng); }), rng);
    const PointCloud c_true =
        data.calbody.object_em.Transformed(object_in_base);
    CalFrame frame;
    frame.em_base_optical =
        AddNoise(data.calbody.em_base_optical.Transformed(f_d), opt_noise, rng);
    frame.object_optical =
        AddNoise(data.calbody.object_optical.Transformed(f_d * object_in_base),
                 opt_noise, rng);
    frame.object_em = AddNoise(c_true, scenario.em_noise_mm, rng);
    data.calreadings.push_back(frame);
    data.truth.c_expected.push_back(c_true);
  }

  PivotScenario em;
  em.num_frames = scenario.num_pivot_frames;
  em.pivot_angle_deg = scenario.pivot_angle_deg;
  em.post = DrawZyx([&] { return Uniform(180, 220, rng); });
  em.noise_sigma_mm = scenario.em_noise_mm;
  const SyntheticPivot em_recording = GeneratePivotRecording(em, rng);
  data.empivot.frames = em_recording.frames;
  data.truth.em_post = em_recording.post;

  // The optical probe pivots about a post given in EM base coordinates; the
  // tracker sees it through the EM base's pose in each frame.
  PivotScenario opt = em;
  opt.num_markers = 6;
  const double post_z = Uniform(180, 220, rng);  // z first, as DrawZyx
  const double post_y = Uniform(380, 420, rng);
  opt.post = Vec3(Uniform(380, 420, rng), post_y, post_z);
  opt.noise_sigma_mm = 0.0;
  const SyntheticPivot opt_recording = GeneratePivotRecording(opt, rng);
  for (const PointCloud& probe_in_base : opt_recording.frames) {
    const Rigid3 f_d = em_base_pose();
    OptFrame frame;
    frame.em_base_optical =
        AddNoise(data.calbody.em_base_optical.Transformed(f_d), opt_noise, rng);
    frame.probe_optical =
        AddNoise(probe_in_base.Transformed(f_d), opt_noise, rng);
    data.optpivot.push_back(frame);
  }
  data.truth.opt_post = opt_recording.post;
  data.auxiliary.em_post_actual = data.truth.em_post;
  data.auxiliary.opt_post_actual = data.truth.opt_post;
  return data;
}

void DistortEmMeasurements(const PolynomialDistortion& distortion,
                           double em_noise_mm, Rng* rng, Pa1Dataset* data) {
  for (CalFrame& frame : data->calreadings) {
    frame.object_em =
        AddNoise(distortion.Apply(frame.object_em), em_noise_mm, rng);
  }
  for (PointCloud& frame : data->empivot.frames) {
    frame = AddNoise(distortion.Apply(frame), em_noise_mm, rng);
  }
}

}  // namespace ciscal
