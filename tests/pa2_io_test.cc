#include "ciscal/core/pa2_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ciscal/core/course_io.h"
#include "ciscal/core/error.h"
#include "ciscal/sim/synthetic.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::StartsWith;

// The writers print two decimals, so a round trip agrees to 0.005 mm.
constexpr double kRounding = 0.005 + 1e-9;

bool Near(const PointCloud& a, const PointCloud& b) {
  return a.size() == b.size() &&
         (a.points() - b.points()).cwiseAbs().maxCoeff() <= kRounding;
}

std::string ErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& error) {
    return error.what();
  }
  return "accepted";
}

class Pa2IoTest : public testing::Test {
 protected:
  std::string Path(const std::string& name) const {
    return dir_.path() + "/" + name;
  }
  std::string Write(const std::string& name, const std::string& text) const {
    return dir_.Write(name, text);
  }
  TempDir dir_;
  Rng rng_{3};
};

TEST_F(Pa2IoTest, CtFiducialsAndOutput2RoundTrip) {
  const PointCloud points = RandomPoints(6, 150.0, &rng_);
  WriteCtFiducials(Path("s-ct-fiducials.txt"), points);
  EXPECT_THAT(ReadFileToString(Path("s-ct-fiducials.txt")),
              StartsWith("6, s-ct-fiducials.txt\n"));
  EXPECT_TRUE(Near(ReadCtFiducials(Path("s-ct-fiducials.txt")), points));
  WriteOutput2(Path("s-output2.txt"), points);
  EXPECT_EQ(ReadFileToString(Path("s-output2.txt")),
            Output2Text(Path("s-output2.txt"), points));
  EXPECT_TRUE(Near(ReadOutput2(Path("s-output2.txt")), points));
}

TEST_F(Pa2IoTest, FrameFilesRoundTrip) {
  std::vector<PointCloud> frames;
  for (int k = 0; k < 4; ++k) frames.push_back(RandomPoints(6, 300.0, &rng_));
  WriteEmFiducials(Path("s-em-fiducialss.txt"), frames);
  EXPECT_THAT(ReadFileToString(Path("s-em-fiducialss.txt")),
              StartsWith("6, 4, s-em-fiducialss.txt\n"));
  WriteEmNav(Path("s-EM-nav.txt"), frames);
  for (const auto& read : {ReadEmFiducials(Path("s-em-fiducialss.txt")),
                           ReadEmNav(Path("s-EM-nav.txt"))}) {
    ASSERT_EQ(read.size(), frames.size());
    for (size_t k = 0; k < frames.size(); ++k) {
      EXPECT_TRUE(Near(read[k], frames[k]));
    }
  }
}

TEST_F(Pa2IoTest, CountsMustMatchTheBody) {
  const std::string path =
      Write("s-em-fiducialss.txt", "2, 2, s\n1, 2, 3\n4, 5, 6\n7, 8, 9\n");
  EXPECT_THAT(ErrorOf([&] { ReadEmFiducials(path); }),
              HasSubstr(path + ":4: the header announces 4 point lines "
                               "(N_G * N_B) but the file has only 3"));
  const std::string list = Write("s-output2.txt", "3, s\n1, 2, 3\n");
  EXPECT_THAT(ErrorOf([&] { ReadOutput2(list); }),
              HasSubstr("announces 3 point lines (N_frames)"));
}

TEST_F(Pa2IoTest, Auxiliary2RoundTrip) {
  Auxiliary2 aux;
  aux.course_ct_to_em = MakeRigid(RandomRotation(&rng_), Vec3(305, 300, 250));
  aux.course_registration_error =
      MakeRigid(Eigen::Matrix3d::Identity(), Vec3(0.25, -0.24, -0.04));
  for (int k = 0; k < 3; ++k) {
    NavTruth nav;
    nav.tip_in_em = Vec3(300 + k, 400, 410);
    nav.tip_in_ct = Vec3(30 + k, 120, 150);
    if (k != 1) nav.course_tip_in_ct = Vec3(31 + k, 121, 151);
    aux.nav.push_back(nav);
  }
  WriteAuxiliary2(Path("s-auxilliary2.txt"), aux);
  const Auxiliary2 read = ReadAuxiliary2(Path("s-auxilliary2.txt"));
  ASSERT_EQ(read.nav.size(), 3u);
  EXPECT_TRUE(read.nav[2].tip_in_ct.isApprox(Vec3(32, 120, 150)));
  EXPECT_TRUE(read.nav[0].tip_in_em.isApprox(Vec3(300, 400, 410)));
  EXPECT_FALSE(read.nav[1].course_tip_in_ct.has_value());
  ASSERT_TRUE(read.course_ct_to_em.has_value());
  EXPECT_TRUE(read.course_ct_to_em->matrix().isApprox(
      aux.course_ct_to_em->matrix(), 1e-9));
  ASSERT_TRUE(read.course_registration_error.has_value());
}

TEST_F(Pa2IoTest, Auxiliary2Refusals) {
  const std::string out_of_order =
      Write("a.txt",
            "x\n0 WRT CT: 1, 2, 3\n0 WRT world: 1, 2, 3\n"
            "2 WRT CT: 1, 2, 3\n");
  EXPECT_THAT(ErrorOf([&] { ReadAuxiliary2(out_of_order); }),
              HasSubstr(out_of_order +
                        ":4: navigation frame 2 out of order; expected 0..1"));
  const std::string no_world = Write("b.txt", "x\n0 WRT CT: 1, 2, 3\n");
  EXPECT_THAT(ErrorOf([&] { ReadAuxiliary2(no_world); }),
              HasSubstr("navigation frame 0 has no \"0 WRT world: x, y, z\""));
  const std::string none = Write("c.txt", "free text\n");
  EXPECT_THAT(ErrorOf([&] { ReadAuxiliary2(none); }),
              HasSubstr(none + ":1: expected lines \"k WRT world: x, y, z\""));
  const std::string incomplete =
      Write("d.txt",
            "x\nEstimated Registration\n P = 1, 2, 3\n R*x = 1, 0, 0\n"
            "0 WRT CT: 1, 2, 3\n0 WRT world: 1, 2, 3\n");
  EXPECT_THAT(ErrorOf([&] { ReadAuxiliary2(incomplete); }),
              HasSubstr("the registration block of line 2 is incomplete"));
  const std::string not_rotation =
      Write("e.txt",
            "x\nEstimated Registration\n P = 1, 2, 3\n R*x = 1, 0, 0\n"
            " R*y = 0, 1, 0\n R*z = 0, 0, -1\n0 WRT CT: 1, 2, 3\n"
            "0 WRT world: 1, 2, 3\n");
  EXPECT_THAT(ErrorOf([&] { ReadAuxiliary2(not_rotation); }),
              HasSubstr("the registration block of line 2 is not a rotation"));
  const std::string bad_number = Write("f.txt", "x\n0 WRT CT: 1, 2, zz\n");
  EXPECT_THAT(ErrorOf([&] { ReadAuxiliary2(bad_number); }),
              HasSubstr(bad_number + ":2: expected a finite number"));
}

// The course's files read as the spec describes them.
TEST(Pa2CourseFilesTest, DebugSetA) {
  const std::string dir = Pa2DataDir();
  if (dir.empty()) GTEST_SKIP() << "PA2 data not found (CISCAL_PA2_DATA_DIR)";
  const std::string root = dir + "/pa2-debug-a";
  EXPECT_EQ(ReadCtFiducials(root + "-ct-fiducials.txt").size(), 6);
  const std::vector<PointCloud> fiducials =
      ReadEmFiducials(root + "-em-fiducialss.txt");
  ASSERT_EQ(fiducials.size(), 6u);
  EXPECT_EQ(fiducials[0].size(), 6);
  EXPECT_EQ(ReadEmNav(root + "-EM-nav.txt").size(), 4u);
  const PointCloud output2 = ReadOutput2(root + "-output2.txt");
  ASSERT_EQ(output2.size(), 4);
  EXPECT_TRUE(output2.point(0).isApprox(Vec3(31.02, 121.12, 148.51)));
  const Auxiliary2 aux = ReadAuxiliary2(root + "-auxilliary2.txt");
  ASSERT_EQ(aux.nav.size(), 4u);
  ASSERT_TRUE(aux.course_ct_to_em.has_value());
  // Set a is clean: the truth maps onto the world through the registration.
  for (const NavTruth& nav : aux.nav) {
    EXPECT_LT((*aux.course_ct_to_em * nav.tip_in_ct - nav.tip_in_em).norm(),
              0.02);
  }
  EXPECT_TRUE(aux.nav[0].tip_in_ct.isApprox(Vec3(31.02, 121.12, 148.51)));
}

}  // namespace
}  // namespace ciscal
