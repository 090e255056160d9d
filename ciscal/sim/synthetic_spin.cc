#include "ciscal/sim/synthetic_spin.h"

#include <glog/logging.h>

#include <Eigen/Geometry>
#include <cmath>

namespace ciscal {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;

// Draws nothing for sigma 0; one draw a statement (DrawZyx).
Vec3 Gaussian3(double sigma, Rng* rng) {
  if (sigma == 0.0) return Vec3::Zero();
  std::normal_distribution<double> normal(0.0, sigma);
  return DrawZyx([&] { return normal(*rng); });
}

Eigen::Matrix3d Exp(const Vec3& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

// An AR(1) series per component: stationary with standard deviation
// `sigma`, correlation exp(-1 / frames) between neighbours (0: none).
class Ar1 {
 public:
  Ar1(double sigma, double frames)
      : sigma_(sigma), rho_(frames > 0.0 ? std::exp(-1.0 / frames) : 0.0) {}
  Vec3 Next(Rng* rng) {
    const Vec3 innovation = Gaussian3(sigma_, rng);
    state_ =
        started_
            ? Vec3(rho_ * state_ + std::sqrt(1.0 - rho_ * rho_) * innovation)
            : innovation;
    started_ = true;
    return state_;
  }

 private:
  double sigma_, rho_;
  bool started_ = false;
  Vec3 state_ = Vec3::Zero();
};

}  // namespace

SpinRecording GenerateSpinRecording(const SpinScenario& s, Rng* rng) {
  CHECK_GE(s.num_frames, 2);
  CHECK_GT(s.shaft_axis.norm(), 0.0);
  SpinRecording out;
  out.tip_mm = s.tip_mm;
  out.shaft_axis = s.shaft_axis.normalized();
  out.divot = s.divot;
  // The tool's starting orientation: uniform (a normalised 4D Gaussian).
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q;
  q.w() = normal(*rng);
  q.x() = normal(*rng);
  q.y() = normal(*rng);
  q.z() = normal(*rng);
  const Eigen::Matrix3d base = q.normalized().toRotationMatrix();
  const Vec3 d = base * out.shaft_axis;
  out.shaft_direction = d;
  // Across the shaft in the tracker frame, for the wobble's tilt.
  const Vec3 across1 = d.unitOrthogonal();
  const Vec3 across2 = d.cross(across1);

  Ar1 wobble(s.wobble_deg * kRadPerDeg, s.wobble_correlation_frames);
  Ar1 drift(s.orientation_error_deg * kRadPerDeg,
            s.orientation_correlation_frames);
  const double range = s.spin_range_deg * kRadPerDeg;
  for (int k = 0; k < s.num_frames; ++k) {
    const double t = static_cast<double>(k) / (s.num_frames - 1);
    const double spin = range * 0.5 * (1.0 - std::cos(kPi * s.spin_sweeps * t));
    const Vec3 tilt = wobble.Next(rng);
    const Eigen::Matrix3d rotation =
        Exp(tilt.x() * across1 + tilt.y() * across2) *
        Eigen::AngleAxisd(spin, d).toRotationMatrix() * base;
    const Rigid3 truth = MakeRigid(rotation, s.divot - rotation * s.tip_mm);
    out.true_poses.push_back(truth);

    const Vec3 error = drift.Next(rng);
    const Vec3 noise = Gaussian3(s.orientation_noise_deg * kRadPerDeg, rng);
    const Vec3 offset = Gaussian3(s.position_noise_mm, rng);
    out.poses.push_back(MakeRigid(Exp(error) * rotation * Exp(noise),
                                  truth.translation() + offset));
  }
  return out;
}

}  // namespace ciscal
