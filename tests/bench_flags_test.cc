// Every benchmark program refuses a flag that is not
// finite or out of range with a one-line message and exit status 1 (they
// aborted in the CRLB, or ran on with NaN).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace ciscal {
namespace {

using testing::HasSubstr;
using testing::Not;

TEST(BenchFlags, OutOfRangeAreRefusedWithAMessage) {
  const std::string accuracy = CISCAL_ACCURACY;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {accuracy + " --pivot_angle_deg=0", "--pivot_angle_deg"},
      {accuracy + " --pivot_angle_deg=nan", "--pivot_angle_deg"},
      {accuracy + " --sigmas=1e300", "--sigmas"},
      {accuracy + " --sigmas=0.1,nan", "--sigmas"},
      {accuracy + " --axis_sigma=0,0,1e300", "--axis_sigma"},
      {accuracy + " --glitch_fraction=nan", "--glitch_fraction"},
      {accuracy + " --distortion=inf", "--distortion"},
      {accuracy + " --markers=100000000", "--markers"},
      {accuracy + " --threads=0", "--threads"},
      {accuracy + " --sweep=distortion --strengths=1e300", "--strengths"},
      {accuracy + " --sweep=registration --points=1e300", "--points"},
      {std::string(CISCAL_PIVOT_ACCURACY) + " --noise_mm=nan", "--noise_mm"},
      {std::string(CISCAL_PIVOT_ACCURACY) + " --pose_loss_scale=nan",
       "loss scale"},
      {std::string(CISCAL_SCENARIOS) + " --trials=0", "--trials"},
      {std::string(CISCAL_REAL_RECORDING) + " --parts=x", "--parts"},
      {std::string(CISCAL_REAL_RECORDING) + " --tracker_accuracy_mm=nan",
       "--tracker_accuracy_mm"},
      {std::string(CISCAL_ROBUST_CHOICE) + " --quantiles=abc", "--quantiles"},
      {std::string(CISCAL_ROBUST_CHOICE) + " --losses=hubber", "hubber"},
      {std::string(CISCAL_SCALE_BENCH) + " --max_pose_frames=0",
       "--max_pose_frames"},
  };
  TempDir dir;
  for (const auto& [command, names] : cases) {
    SCOPED_TRACE(command);
    const CommandResult run =
        RunCommand("cd '" + dir.path() + "' && timeout 60 " + command);
    EXPECT_EQ(run.exit_code, 1) << run.output();
    EXPECT_THAT(run.err, HasSubstr(names));
    EXPECT_THAT(run.err, Not(HasSubstr("Check failed")));
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
}

}  // namespace
}  // namespace ciscal
