#include "ciscal/core/transform_repository.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/sim/synthetic.h"
#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;

TEST(TransformName, SplitsAtTheOneToBeforeACapital) {
  std::string from, to;
  ASSERT_TRUE(SplitTransformName("StylusToReference", &from, &to));
  EXPECT_EQ(from, "Stylus");
  EXPECT_EQ(to, "Reference");
  ASSERT_TRUE(SplitTransformName("ToolToTracker", &from, &to));
  EXPECT_EQ(from, "Tool");
  ASSERT_TRUE(SplitTransformName("Probe2ToTracker0", &from, &to));
  EXPECT_EQ(to, "Tracker0");
  EXPECT_FALSE(SplitTransformName("AToBToC", &from, &to));  // ambiguous
  EXPECT_FALSE(SplitTransformName("Stylus", &from, &to));
  EXPECT_FALSE(SplitTransformName("ToTracker", &from, &to));
  EXPECT_FALSE(SplitTransformName("Stylustotracker", &from, &to));
}

TEST(TransformChain, FindsTheShortestChainThroughStoredTransforms) {
  const std::vector<std::string> stored = {
      "StylusToTracker", "ReferenceToTracker", "RasToReference", "ImageToProbe",
      "AToBToC"};
  std::vector<TransformStep> chain =
      FindTransformChain(stored, "Stylus", "Reference");
  ASSERT_EQ(chain.size(), 2u);
  EXPECT_EQ(DescribeTransformChain(chain),
            "ReferenceToTracker^-1 * StylusToTracker");
  chain = FindTransformChain(stored, "Stylus", "Ras");
  EXPECT_EQ(DescribeTransformChain(chain),
            "RasToReference^-1 * ReferenceToTracker^-1 * StylusToTracker");
  EXPECT_TRUE(FindTransformChain(stored, "Image", "Tracker").empty());
  EXPECT_TRUE(FindTransformChain(stored, "A", "C").empty());
  EXPECT_TRUE(FindTransformChain(stored, "Stylus", "Stylus").empty());
}

TEST(TransformChain, ComposesInTheOrderOfTheChain) {
  Rng rng(5);
  const Rigid3 stylus_to_tracker = RandomRigid(100.0, &rng);
  const Rigid3 reference_to_tracker = RandomRigid(100.0, &rng);
  const std::vector<TransformStep> chain = FindTransformChain(
      {"StylusToTracker", "ReferenceToTracker"}, "Stylus", "Reference");
  ASSERT_EQ(chain.size(), 2u);
  std::vector<Rigid3> parts;
  for (const TransformStep& step : chain) {
    parts.push_back(step.name == "StylusToTracker" ? stylus_to_tracker
                                                   : reference_to_tracker);
  }
  const Rigid3 composed = ComposeTransformChain(chain, parts);
  const Vec3 p(1, 2, 3);
  // A stylus point in tracker coordinates, seen from the reference.
  EXPECT_LT(
      (composed * p - reference_to_tracker.inverse() * (stylus_to_tracker * p))
          .norm(),
      1e-9);
}

// The test's own reading of a PLUS header: per frame and transform name,
// the 16 numbers and the status, from the "Seq_FrameNNNN_<Name>Transform"
// and "...TransformStatus" lines.
struct HandParsed {
  std::map<int, std::map<std::string, Eigen::Matrix4d>> matrices;
  std::map<int, std::map<std::string, std::string>> status;
};

HandParsed ParseByHand(const std::string& path) {
  HandParsed parsed;
  std::ifstream file(path);
  std::string line;
  while (std::getline(file, line)) {
    if (line.rfind("Seq_Frame", 0) != 0) continue;
    const int frame = std::stoi(line.substr(9, 4));
    const std::string key = line.substr(14, line.find(" =") - 14);
    std::istringstream value(line.substr(line.find('=') + 1));
    const std::string status_suffix = "TransformStatus";
    if (key.size() > status_suffix.size() &&
        key.compare(key.size() - status_suffix.size(), status_suffix.size(),
                    status_suffix) == 0) {
      value >> parsed.status[frame][key.substr(0, key.size() - 15)];
    } else if (key.size() > 9 &&
               key.compare(key.size() - 9, 9, "Transform") == 0) {
      Eigen::Matrix4d m;
      for (int i = 0; i < 16; ++i) value >> m(i / 4, i % 4);
      parsed.matrices[frame][key.substr(0, key.size() - 9)] = m;
    }
  }
  return parsed;
}

// StylusToReference from a file holding StylusToTracker and
// ReferenceToTracker equals composing the matrices by hand.
TEST(TransformChain, SharedPlusFileGivesStylusToReferenceAsComposedByHand) {
  const std::string pa1 = CourseDataDir();
  const std::string path =
      pa1 + "/../real/plus/ReferenceToRASCalibration.igs.mha";
  if (pa1.empty() || !PathExists(path)) GTEST_SKIP() << "no " << path;
  const HandParsed hand = ParseByHand(path);
  ASSERT_EQ(hand.matrices.size(), 93u);
  PoseReadOptions options;
  options.transform_name = "StylusToReference";
  const PoseRecording rec = ReadPoseRecording(path, options);
  EXPECT_EQ(rec.transform_name, "StylusToReference");
  ASSERT_EQ(rec.notes.size(), 1u);
  EXPECT_EQ(rec.notes[0],
            "StylusToReference = ReferenceToTracker^-1 * StylusToTracker "
            "(composed per frame)");
  size_t expected_frames = 0;
  for (const auto& [frame, matrices] : hand.matrices) {
    expected_frames += hand.status.at(frame).at("StylusToTracker") == "OK" &&
                       hand.status.at(frame).at("ReferenceToTracker") == "OK";
  }
  ASSERT_EQ(rec.poses.size(), expected_frames);
  double worst = 0.0;
  for (size_t k = 0; k < rec.poses.size(); ++k) {
    const auto& m = hand.matrices.at(rec.frame_indices[k]);
    const Eigen::Matrix4d by_hand =
        m.at("ReferenceToTracker").inverse() * m.at("StylusToTracker");
    worst = std::max(worst,
                     (rec.poses[k].matrix() - by_hand).cwiseAbs().maxCoeff());
  }
  // The reader makes each rotation exactly orthonormal; the file's are
  // orthonormal to about 1e-9.
  EXPECT_LT(worst, 1e-6);
  // The inverse direction through the same chain.
  options.transform_name = "ReferenceToStylusTransform";
  const PoseRecording inverse = ReadPoseRecording(path, options);
  ASSERT_EQ(inverse.poses.size(), rec.poses.size());
  EXPECT_TRUE((inverse.poses[3] * rec.poses[3]).matrix().isIdentity(1e-9));
}

// A frame counts only when every transform of the chain is OK.
TEST(TransformChain, AFrameCountsOnlyWhenEveryTransformUsedIsOk) {
  const std::string head = "ObjectType = Image\nNDims = 3\n";
  const std::string a = "1 0 0 5 0 1 0 6 0 0 1 7 0 0 0 1";
  const std::string b = "0 -1 0 1 1 0 0 2 0 0 1 3 0 0 0 1";
  std::string text = head;
  const char* stylus_status[] = {"OK", "OK", "MISSING"};
  const char* reference_status[] = {"OK", "OUT_OF_VIEW", "OK"};
  for (int f = 0; f < 3; ++f) {
    const std::string prefix = "Seq_Frame000" + std::to_string(f) + "_";
    text += prefix + "StylusToTrackerTransform = " + a + "\n" + prefix +
            "StylusToTrackerTransformStatus = " + stylus_status[f] + "\n" +
            prefix + "ReferenceToTrackerTransform = " + b + "\n" + prefix +
            "ReferenceToTrackerTransformStatus = " + reference_status[f] + "\n";
  }
  const PoseRecording rec =
      ParsePlusSequenceHeader("chain.mha", text, "StylusToReference");
  EXPECT_EQ(rec.frame_ids, (std::vector<std::string>{"0"}));
  EXPECT_EQ(DescribeSkipped(rec),
            "2 of 3 frames skipped: 1 ReferenceToTrackerTransformStatus "
            "OUT_OF_VIEW, 1 StylusToTrackerTransformStatus MISSING");
}

}  // namespace
}  // namespace ciscal
