#include "ciscal/sim/synthetic_pa2.h"

#include <cmath>

namespace ciscal {
namespace {

// A probe orientation tilted up to `max_deg` from the tracker's axes.
Eigen::Matrix3d Tilted(double max_deg, Rng* rng) {
  std::uniform_real_distribution<double> angle(-max_deg * M_PI / 180.0,
                                               max_deg * M_PI / 180.0);
  const Vec3 axis = RandomRotation(rng).col(0);
  return Eigen::AngleAxisd(angle(*rng), axis).toRotationMatrix();
}

}  // namespace

Pa2Dataset GeneratePa2Dataset(const Pa2Scenario& scenario, Rng* rng) {
  Pa2Dataset data;
  data.pa1 = GeneratePa1Dataset(scenario.pa1, rng);
  // The EM probe again, with its truth kept.
  PivotScenario em;
  em.num_frames = scenario.pa1.num_pivot_frames;
  em.pivot_angle_deg = scenario.pa1.pivot_angle_deg;
  em.post = data.pa1.truth.em_post;
  em.noise_sigma_mm = scenario.pa1.em_noise_mm;
  const SyntheticPivot probe = GeneratePivotRecording(em, rng);
  data.pa1.empivot.frames = probe.frames;

  // Fiducials around the EM post's neighbourhood; CT is a rigid image of it.
  const Vec3 centre = em.post + Vec3(100.0, 100.0, 100.0);
  const PointCloud fiducials_in_em(
      (RandomPoints(scenario.num_fiducials, scenario.fiducial_half_size_mm, rng)
           .points()
           .colwise() +
       centre));
  data.ct_to_em = RandomRigid(200.0, rng);
  data.ct_fiducials = fiducials_in_em.Transformed(data.ct_to_em.inverse());
  const auto touch = [&](const Vec3& target) {
    const Eigen::Matrix3d rotation = Tilted(em.pivot_angle_deg, rng);
    const Rigid3 pose = MakeRigid(rotation, target - rotation * probe.tip);
    return AddNoise(probe.geometry.Transformed(pose), em.noise_sigma_mm, rng);
  };
  for (int j = 0; j < fiducials_in_em.size(); ++j) {
    data.em_fiducials.push_back(touch(fiducials_in_em.point(j)));
  }
  const PointCloud targets_in_em((
      RandomPoints(scenario.num_nav_frames, scenario.fiducial_half_size_mm, rng)
          .points()
          .colwise() +
      centre));
  data.output2 = targets_in_em.Transformed(data.ct_to_em.inverse());
  for (int k = 0; k < targets_in_em.size(); ++k) {
    data.em_nav.push_back(touch(targets_in_em.point(k)));
    NavTruth nav;
    nav.tip_in_em = targets_in_em.point(k);
    nav.tip_in_ct = data.output2.point(k);
    data.auxiliary2.nav.push_back(nav);
  }
  return data;
}

void DistortPa2EmMeasurements(const PolynomialDistortion& distortion,
                              double em_noise_mm, Rng* rng, Pa2Dataset* data) {
  DistortEmMeasurements(distortion, em_noise_mm, rng, &data->pa1);
  for (std::vector<PointCloud>* frames : {&data->em_fiducials, &data->em_nav}) {
    for (PointCloud& frame : *frames) {
      frame = AddNoise(distortion.Apply(frame), em_noise_mm, rng);
    }
  }
}

void WritePa2Dataset(const std::string& root, const Pa2Dataset& data) {
  const auto path = [&root](const char* kind) {
    return root + "-" + kind + ".txt";
  };
  WriteCalBody(path("calbody"), data.pa1.calbody);
  WriteCalReadings(path("calreadings"), data.pa1.calreadings);
  WriteEmPivot(path("empivot"), data.pa1.empivot);
  WriteOptPivot(path("optpivot"), data.pa1.optpivot);
  WriteCtFiducials(path("ct-fiducials"), data.ct_fiducials);
  WriteEmFiducials(path("em-fiducialss"), data.em_fiducials);
  WriteEmNav(path("EM-nav"), data.em_nav);
  WriteOutput2(path("output2"), data.output2);
  WriteAuxiliary2(path("auxilliary2"), data.auxiliary2);
}

}  // namespace ciscal
