// Degenerate geometry, from the library and from pa1_app: each refused with
// a message saying what was seen, what is needed and where (which frame,
// which registration), never a number.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "ciscal/core/error.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

PointCloud FirstPoints(const PointCloud& cloud, int n) {
  return PointCloud(cloud.points().leftCols(n));
}

PointCloud Collinear(int n) {
  Eigen::Matrix3Xd line(3, n);
  for (int i = 0; i < n; ++i) line.col(i) = Vec3(1, 2, 3) * (10.0 * i);
  return PointCloud(line);
}

Pa1Dataset GoodData() {
  Rng rng(77);
  return GeneratePa1Dataset(Pa1Scenario{}, &rng);
}

Pa1Input InputOf(const Pa1Dataset& data) {
  return Pa1Input{data.calbody, data.calreadings, data.empivot, data.optpivot};
}

TEST(DegenerateGeometry, PointsWithinANanometreAreOnePoint) {
  Rng rng(1);
  const PointCloud tiny(RandomPoints(5, 1e-9, &rng).points());
  EXPECT_THAT([&] { Register(RegistrationMethod::kHorn, tiny, tiny); },
              ThrowsMessage<InputError>(HasSubstr("all identical")));
}

TEST(DegenerateGeometry, NonFinitePointsAreRefused) {
  Rng rng(2);
  const PointCloud good = RandomPoints(4, 10.0, &rng);
  Eigen::Matrix3Xd bad = good.points();
  bad(1, 2) = std::nan("");
  EXPECT_THAT(
      [&] { Register(RegistrationMethod::kSvd, good, PointCloud(bad)); },
      ThrowsMessage<InputError>(HasSubstr("measured points hold NaN")));
}

TEST(DegenerateGeometry, IdenticalPivotFramesAreTooLittleRotation) {
  const std::vector<PointCloud> frames(12, GoodData().empivot.frames[0]);
  EXPECT_THAT([&] { CalibrateMarkerPivot(frames, RegistrationMethod::kHorn); },
              ThrowsMessage<InputError>(HasSubstr(
                  "the probe turned through 0.00 degrees at most, at least "
                  "15.0 are needed")));
}

TEST(DegenerateGeometry, ProbeFrameWithOtherMarkerCountNamesTheFrame) {
  std::vector<PointCloud> frames = GoodData().empivot.frames;
  frames[2] = FirstPoints(frames[2], 5);
  EXPECT_THAT(
      [&] { EstimateProbePoses(frames, RegistrationMethod::kHorn); },
      ThrowsMessage<InputError>(HasSubstr(
          "frame 3 (frame 1's markers onto it): registration of mismatched "
          "point sets: 6 model points but 5 measured points")));
}

TEST(DegenerateGeometry, PipelineNamesTheFrameAndTheRegistration) {
  Pa1Dataset data = GoodData();
  data.calbody.object_optical = Collinear(8);
  EXPECT_THAT([&] { RunPa1(InputOf(data)); },
              ThrowsMessage<InputError>(HasSubstr(
                  "calibration frame 1, F_A (a_i onto A_i): degenerate "
                  "registration: the model points are collinear")));
}

// A data set spoiled in one way, and what pa1_app must say about it.
struct SpoiledSet {
  std::string name;
  std::function<void(Pa1Dataset*)> spoil;
  std::string says;
};

void PrintTo(const SpoiledSet& set, std::ostream* os) { *os << set.name; }

const std::vector<SpoiledSet>& SpoiledSets() {
  static const std::vector<SpoiledSet> sets = {
      {"two_em_base_markers",
       [](Pa1Dataset* data) {
         data->calbody.em_base_optical =
             FirstPoints(data->calbody.em_base_optical, 2);
         for (CalFrame& f : data->calreadings) {
           f.em_base_optical = FirstPoints(f.em_base_optical, 2);
         }
         for (OptFrame& f : data->optpivot) {
           f.em_base_optical = FirstPoints(f.em_base_optical, 2);
         }
       },
       "calibration frame 1, F_D (d_i onto D_i): registration needs at least "
       "3 points, got 2"},
      {"collinear_object_markers",
       [](Pa1Dataset* data) { data->calbody.object_optical = Collinear(8); },
       "calibration frame 1, F_A (a_i onto A_i): degenerate registration: the "
       "model points are collinear"},
      {"identical_markers_in_a_frame",
       [](Pa1Dataset* data) {
         data->calreadings[3].em_base_optical =
             PointCloud(Eigen::Matrix3Xd::Constant(3, 8, 5.0));
       },
       "calibration frame 4, F_D (d_i onto D_i): degenerate registration: the "
       "measured points are all identical"},
      {"identical_em_pivot_frames",
       [](Pa1Dataset* data) {
         for (PointCloud& f : data->empivot.frames) {
           f = data->empivot.frames[0];
         }
       },
       "EM pivot: too little rotation for pivot calibration: the probe turned "
       "through 0.00 degrees at most, at least 15.0 are needed"},
      {"em_pivot_about_one_axis",
       [](Pa1Dataset* data) {
         const PointCloud first = data->empivot.frames[0];
         for (size_t k = 0; k < data->empivot.frames.size(); ++k) {
           data->empivot.frames[k] = first.Transformed(MakeRigid(
               Eigen::AngleAxisd(0.05 * k, Vec3::UnitX()).toRotationMatrix(),
               Vec3::Zero()));
         }
       },
       "EM pivot: pivot calibration is degenerate: the rotations (nearly) "
       "share one axis"},
      {"two_em_probe_markers",
       [](Pa1Dataset* data) {
         for (PointCloud& f : data->empivot.frames) f = FirstPoints(f, 2);
       },
       "EM pivot: frame 1 (frame 1's markers onto it): registration needs at "
       "least 3 points, got 2"},
      {"calreadings_counts_disagree_with_calbody",
       [](Pa1Dataset* data) {
         for (CalFrame& f : data->calreadings) {
           f.object_em = FirstPoints(f.object_em, 26);
         }
       },
       "-calreadings.txt:1: inconsistent data set: N_C is 26 but the "
       "calbody's is 27; they must agree"},
      {"optpivot_counts_disagree_with_calbody",
       [](Pa1Dataset* data) {
         for (OptFrame& f : data->optpivot) {
           f.em_base_optical = FirstPoints(f.em_base_optical, 7);
         }
       },
       "-optpivot.txt:1: inconsistent data set: N_D is 7 but the calbody's "
       "is 8; they must agree"},
  };
  return sets;
}

class DegenerateSetAppTest : public testing::TestWithParam<SpoiledSet> {};

TEST_P(DegenerateSetAppTest, Pa1AppRefusesSayingWhatAndWhere) {
  Pa1Dataset data = GoodData();
  GetParam().spoil(&data);
  TempDir dir;
  std::filesystem::create_directories(dir.path() + "/my set");
  const std::string root = dir.path() + "/my set/s";
  WriteCalBody(root + "-calbody.txt", data.calbody);
  WriteCalReadings(root + "-calreadings.txt", data.calreadings);
  WriteEmPivot(root + "-empivot.txt", data.empivot);
  WriteOptPivot(root + "-optpivot.txt", data.optpivot);
  const std::string out_dir = dir.path() + "/out";
  const CommandResult run =
      RunCommand(std::string(CISCAL_PA1_APP) + " '" + root +
                 "' --output_dir='" + out_dir + "'");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_THAT(run.err, testing::StartsWith("error: "));
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "not one line";
  EXPECT_THAT(run.err, HasSubstr(GetParam().says));
  EXPECT_FALSE(PathExists(out_dir));
}

INSTANTIATE_TEST_SUITE_P(Sets, DegenerateSetAppTest,
                         testing::ValuesIn(SpoiledSets()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace ciscal
