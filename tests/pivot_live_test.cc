// pivot_live against igtl_replay on loopback, as a user runs them: the live
// answer against pivot_app's offline one, the stopping reasons, --record,
// --send_result, and the faults the replay server injects. No test depends
// on how fast the machine is: streams are fast where the answer matters
// and slow (seconds) where a time limit must come first.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <random>
#include <string>

#include "ciscal/core/pose_io.h"
#include "ciscal/core/string_util.h"
#include "ciscal/sim/random.h"
#include "test_support.h"

namespace ciscal {
namespace {

struct LiveRun {
  CommandResult live;
  std::string replay;  // what igtl_replay printed
};

// Starts igtl_replay on a free port (it binds port 0 and prints the port),
// runs pivot_live against it, and waits for both. `before_live` runs in the
// shell with the port in $P (e.g. to start pivot_live in the background).
LiveRun RunLive(const TempDir& dir, const std::string& replay_args,
                const std::string& live_args) {
  const std::string replay_out = dir.path() + "/replay.out";
  const std::string script = "(timeout 300 " CISCAL_IGTL_REPLAY " --port=0 " +
                             replay_args + " >'" + replay_out +
                             "' 2>&1 & R=$!; "
                             "for i in $(seq 1200); do grep -q ' on port ' '" +
                             replay_out +
                             "' && break; sleep 0.05; done; "
                             "P=$(sed -n 's/.* on port \\([0-9]*\\)$/\\1/p' '" +
                             replay_out +
                             "'); timeout 300 " CISCAL_PIVOT_LIVE
                             " --igtl=127.0.0.1:$P " +
                             live_args + "; S=$?; wait $R; exit $S)";
  LiveRun run;
  run.live = RunCommand(script);
  run.replay = ReadFileToString(replay_out);
  return run;
}

// The numbers of a JSON field's array ("tip": [x, y, z]) or its one number.
std::vector<double> JsonNumbers(const std::string& json,
                                const std::string& name) {
  const std::string key = "\"" + name + "\": ";
  const size_t at = json.find(key);
  std::vector<double> values;
  if (at == std::string::npos) return values;
  const char* p = json.c_str() + at + key.size();
  if (*p == '[') ++p;
  for (;;) {
    char* end = nullptr;
    const double value = std::strtod(p, &end);
    if (end == p) break;
    values.push_back(value);
    p = end;
    while (*p == ',' || *p == ' ') ++p;
  }
  return values;
}

std::string JsonText(const std::string& json, const std::string& name) {
  const std::string key = "\"" + name + "\": \"";
  const size_t at = json.find(key);
  if (at == std::string::npos) return "<no " + name + ">";
  const size_t start = at + key.size();
  return json.substr(start, json.find('"', start) - start);
}

void ExpectSameAnswer(const std::string& live, const std::string& offline,
                      double tolerance_mm) {
  for (const char* field : {"tip", "post"}) {
    const std::vector<double> a = JsonNumbers(live, field);
    const std::vector<double> b = JsonNumbers(offline, field);
    ASSERT_EQ(a.size(), 3u) << live;
    ASSERT_EQ(b.size(), 3u) << offline;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(a[i], b[i], tolerance_mm) << field << " " << i;
    }
  }
  EXPECT_EQ(JsonNumbers(live, "frames"), JsonNumbers(offline, "frames"));
  // Live numbers the composed frames 0, 1, ...; a file may skip numbers.
  EXPECT_EQ(JsonNumbers(live, "rejected_frames").size(),
            JsonNumbers(offline, "rejected_frames").size());
}

// A synthetic pivot recording (synth_poses_app) of `frames` frames, written
// as 4x4 matrices, PLUS and CSV; returns its PLUS file.
std::string SynthRecording(const TempDir& dir, int frames) {
  const CommandResult made = RunCommand(
      std::string(CISCAL_SYNTH_POSES_APP) + " --out_dir=" + dir.path() +
      " --frames=" + std::to_string(frames) + " --seed=3");
  EXPECT_EQ(made.exit_code, 0) << made.output();
  return dir.path() + "/pivot.igs.mha";
}

CommandResult PivotApp(const std::string& args) {
  return RunCommand(std::string(CISCAL_PIVOT_APP) + " --format=json " + args);
}

// OpenIGTLink sends float32: a translation of 2 m is rounded by up to
// 1.2e-4 mm, a rotation entry by 6e-8; averaged over hundreds of frames the
// answer moves far less (5e-7 mm on the real recording).
constexpr double kFloat32ToleranceMm = 1e-4;

// pivot_live (every frame kept, no target) on `file` served at full speed,
// against pivot_app on the file: the same answer within float32 rounding.
// Returns pivot_live's JSON.
std::string ExpectLiveEqualsOffline(const TempDir& dir, const std::string& file,
                                    const std::string& replay_args,
                                    const std::string& live_args,
                                    const std::string& offline_args) {
  const LiveRun run = RunLive(
      dir, "'" + file + "' --rate_hz=100000 --linger_seconds=0 " + replay_args,
      "--target_r95_mm=0 --gate=false --format=json " + live_args);
  EXPECT_EQ(run.live.exit_code, 0) << run.live.output() << run.replay;
  const CommandResult offline =
      PivotApp("--poses='" + file + "' " + offline_args);
  EXPECT_EQ(offline.exit_code, 0) << offline.output();
  ExpectSameAnswer(run.live.out, offline.out, kFloat32ToleranceMm);
  return run.live.out;
}

// A shared file at `path` from the real recording's folder; empty when it
// does not exist.
std::string SharedFile(const std::string& path) {
  const std::string real = RealPivotRecordingDir();
  return !real.empty() && PathExists(real + path) ? real + path : "";
}

TEST(PivotLiveTest, EqualsPivotAppOnTheRealRecording) {
  const std::string real = RealPivotRecordingDir();
  if (real.empty()) GTEST_SKIP() << "no shared real recording";
  TempDir dir;
  const std::string live =
      ExpectLiveEqualsOffline(dir, real, "", "--transform=StylusToTracker", "");
  EXPECT_EQ(JsonText(live, "stopped_because"), "stream_ended");
  EXPECT_EQ(JsonNumbers(live, "frames_received"), std::vector<double>{1151});
}

// With its defaults pivot_live keeps every frame, as pivot_app keeps every
// frame of the folder: the same 1151 frames, the same static and transit
// frames, and the same answer within the stream's float32 rounding (5e-7 mm
// on this recording).
TEST(PivotLiveTest, DefaultsGiveTheSameFramesAndAnswerAsPivotApp) {
  const std::string real = RealPivotRecordingDir();
  if (real.empty()) GTEST_SKIP() << "no shared real recording";
  TempDir dir;
  const LiveRun run =
      RunLive(dir, "'" + real + "' --rate_hz=100000 --linger_seconds=0",
              "--transform=StylusToTracker --target_r95_mm=0 --format=json");
  ASSERT_EQ(run.live.exit_code, 0) << run.live.output() << run.replay;
  const CommandResult offline = PivotApp("--poses='" + real + "'");
  ASSERT_EQ(offline.exit_code, 0) << offline.output();
  ExpectSameAnswer(run.live.out, offline.out, 1e-6);
  EXPECT_EQ(JsonNumbers(run.live.out, "frames"), std::vector<double>{1151});
  EXPECT_EQ(JsonNumbers(run.live.out, "frames_received"),
            std::vector<double>{1151});
  EXPECT_EQ(JsonNumbers(run.live.out, "static_frames").size(),
            JsonNumbers(offline.out, "static_frames").size());
  EXPECT_EQ(JsonNumbers(run.live.out, "transit_frames").size(),
            JsonNumbers(offline.out, "transit_frames").size());
}

// PLUS streams StylusToTracker and ReferenceToTracker; pivot_live composes
// StylusToReference from them, as pivot_app does from the file.
TEST(PivotLiveTest, ComposesThePlusTransformAsPivotAppDoes) {
  const std::string plus =
      SharedFile("/../plus/ReferenceToRASCalibration.igs.mha");
  if (plus.empty()) GTEST_SKIP() << "no shared PLUS file";
  TempDir dir;
  // Not a pivot recording (the robust method refuses it): the closed form.
  const std::string live = ExpectLiveEqualsOffline(
      dir, plus, "--transforms=StylusToTracker,ReferenceToTracker",
      "--transform=StylusToReference --method=algebraic",
      "--transform=StylusToReference --method=horn");
  EXPECT_NE(live.find("ReferenceToTracker^-1 * StylusToTracker"),
            std::string::npos)
      << live;
}

// The synthetic recording as PLUS Server streams a tool against a moving
// reference: StylusToTracker and ReferenceToTracker per frame (the
// reference's pose random), one frame's reference MISSING.
std::string TwoTransformPlus(const TempDir& dir, const std::string& source) {
  const PoseRecording recording = ReadPoseRecording(source);
  Rng rng = TrialRng(11, 0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::string text = "ObjectType = Image\nNDims = 3\nDimSize = 0 0 " +
                     std::to_string(recording.poses.size()) +
                     "\nElementType = MET_UCHAR\n";
  const auto matrix = [](const Rigid3& pose) {
    std::string values;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        values += StringPrintf(" %.9f", pose.matrix()(i, j));
      }
    }
    return values;
  };
  for (size_t k = 0; k < recording.poses.size(); ++k) {
    Rigid3 reference = Rigid3::Identity();
    // One draw a statement, in the order gcc drew the data this was tuned on.
    const double axis_y = unit(rng);
    const double axis_x = unit(rng);
    const double angle = 0.2 * unit(rng);
    reference.linear() =
        Eigen::AngleAxisd(angle, Vec3(axis_x, axis_y, 1.0).normalized())
            .toRotationMatrix();
    reference.translation() =
        DrawZyx([&] { return 50 * unit(rng); }) + Vec3(0, 0, 1000);
    const std::string frame = StringPrintf("Seq_Frame%04zu_", k);
    const bool missing = k == 7;
    text +=
        frame +
        "StylusToTrackerTransform =" + matrix(reference * recording.poses[k]) +
        "\n" + frame + "StylusToTrackerTransformStatus = OK\n" + frame +
        "ReferenceToTrackerTransform =" +
        matrix(missing ? Rigid3::Identity() : reference) + "\n" + frame +
        "ReferenceToTrackerTransformStatus = " + (missing ? "MISSING" : "OK") +
        "\n";
  }
  return dir.Write("two.igs.mha", text + "ElementDataFile = LOCAL\n");
}

TEST(PivotLiveTest, ComposesAgainstAMovingReference) {
  TempDir dir;
  const std::string plus = TwoTransformPlus(dir, SynthRecording(dir, 300));
  const std::string live = ExpectLiveEqualsOffline(
      dir, plus, "--transforms=StylusToTracker,ReferenceToTracker",
      "--transform=StylusToReference", "--transform=StylusToReference");
  // 298 frames of the synthetic recording, one without its reference.
  EXPECT_EQ(JsonNumbers(live, "frames_received"), std::vector<double>{297});
}

// --record holds the frames used: pivot_app on it gives the live answer (to
// the 9 decimals the PLUS writer prints), with the gate on too.
TEST(PivotLiveTest, RecordRoundTrips) {
  TempDir dir;
  const std::string source = SynthRecording(dir, 300);
  const std::string record = dir.path() + "/live.igs.mha";
  const LiveRun run =
      RunLive(dir,
              "'" + source +
                  "' --rate_hz=100000 "
                  "--linger_seconds=0",
              "--transform=StylusToReference --gate "
              "--target_r95_mm=0 --format=json --record='" +
                  record + "' --output='" + dir.path() + "/live.json'");
  ASSERT_EQ(run.live.exit_code, 0) << run.live.output() << run.replay;
  const CommandResult offline = PivotApp("--poses='" + record + "'");
  ASSERT_EQ(offline.exit_code, 0) << offline.output();
  ExpectSameAnswer(run.live.out, offline.out, 1e-6);
  EXPECT_EQ(ReadFileToString(dir.path() + "/live.json"), run.live.out);
}

// pivot_live --format=json on the synthetic recording served with
// `replay_args`: the exit status and stopped_because as expected.
LiveRun ExpectStop(const TempDir& dir, int frames,
                   const std::string& replay_args, const std::string& live_args,
                   int exit_code, const std::string& reason) {
  const std::string source = SynthRecording(dir, frames);
  const LiveRun run =
      RunLive(dir, "'" + source + "' " + replay_args,
              "--transform=StylusToReference --format=json " + live_args);
  EXPECT_EQ(run.live.exit_code, exit_code) << run.live.output() << run.replay;
  EXPECT_EQ(JsonText(run.live.out, "stopped_because"), reason);
  return run;
}

TEST(PivotLiveTest, StopsAtALooseTargetAndSaysWhy) {
  TempDir dir;
  const LiveRun run =
      ExpectStop(dir, 1000, "--rate_hz=100000 --linger_seconds=0",
                 "--target_r95_mm=1", 0, "target_reached");
  const std::vector<double> received =
      JsonNumbers(run.live.out, "frames_received");
  ASSERT_EQ(received.size(), 1u);
  EXPECT_LT(received[0], 1000);
  const std::vector<double> radius =
      JsonNumbers(run.live.out, "post_radius_95_mm");
  ASSERT_EQ(radius.size(), 1u);
  EXPECT_LT(radius[0], 1.0);
}

TEST(PivotLiveTest, StopsAtMaxFrames) {
  TempDir dir;
  const LiveRun run =
      ExpectStop(dir, 300, "--rate_hz=100000 --linger_seconds=0",
                 "--target_r95_mm=0 --max_frames=120", 0, "max_frames");
  EXPECT_EQ(JsonNumbers(run.live.out, "frames_received"),
            std::vector<double>{120});
}

// An impossible target at 50 frames a second (a 20 s stream): the 2 s
// limit comes first.
TEST(PivotLiveTest, StopsAtMaxSecondsWithAnImpossibleTarget) {
  TempDir dir;
  const LiveRun run =
      ExpectStop(dir, 1000, "--rate_hz=50 --linger_seconds=0",
                 "--target_r95_mm=0.0001 --max_seconds=2", 0, "max_seconds");
  EXPECT_NE(run.replay.find("client gone"), std::string::npos) << run.replay;
}

// The server goes away inside a message: what arrived is reported, exit 3.
TEST(PivotLiveTest, ReportsWhatArrivedWhenTheServerGoesAway) {
  TempDir dir;
  const LiveRun run = ExpectStop(
      dir, 300, "--rate_hz=100000 --fault=truncate --fault_every=150",
      "--target_r95_mm=0", 3, "connection_lost");
  EXPECT_EQ(JsonNumbers(run.live.out, "frames_received"),
            std::vector<double>{150});
}

// Ctrl-C once an estimate is on the terminal: the report still comes.
// Ctrl-C, and the signals a session manager or a closed terminal sends
// (TERM, HUP, which used to end it with nothing saved): the report comes,
// and the record is written.
TEST(PivotLiveTest, CtrlCTermAndHupStopAndReport) {
  for (const char* signal : {"INT", "TERM", "HUP"}) {
    TempDir dir;
    const std::string source = SynthRecording(dir, 1000);
    const std::string err = dir.path() + "/live.err";
    const std::string record = dir.path() + "/live.igs.mha";
    const LiveRun run = RunLive(
        dir, "'" + source + "' --rate_hz=100 --linger_seconds=0",
        "--transform=StylusToReference --target_r95_mm=0 --record='" + record +
            "' 2>'" + err +
            "' & L=$!; for i in $(seq 1200); do grep -q 'radius' '" + err +
            "' && break; sleep 0.05; done; kill -" + signal + " $L; wait $L");
    ASSERT_EQ(run.live.exit_code, 0)
        << signal << run.live.output() << run.replay;
    EXPECT_NE(run.live.out.find("stopped  interrupted"), std::string::npos)
        << signal << run.live.out << ReadFileToString(err);
    EXPECT_NE(run.live.out.find("post "), std::string::npos) << signal;
    EXPECT_TRUE(PathExists(record)) << signal;
  }
}

// The tip goes back to the server as a TRANSFORM (igtl_replay prints it).
TEST(PivotLiveTest, SendsTheResultBack) {
  TempDir dir;
  const std::string source = SynthRecording(dir, 300);
  const LiveRun run = RunLive(
      dir, "'" + source + "' --rate_hz=100000 --linger_seconds=120",
      "--transform=StylusToReference --target_r95_mm=0 --max_frames=200 "
      "--send_result=StylusTipToStylus --format=json");
  ASSERT_EQ(run.live.exit_code, 0) << run.live.output() << run.replay;
  const std::vector<double> tip = JsonNumbers(run.live.out, "tip");
  ASSERT_EQ(tip.size(), 3u);
  const size_t at = run.replay.find("received TRANSFORM StylusTipToStylus:");
  ASSERT_NE(at, std::string::npos) << run.replay;
  std::vector<double> sent;
  const char* p = run.replay.c_str() + run.replay.find(':', at) + 1;
  for (int i = 0; i < 12; ++i) {
    char* end = nullptr;
    sent.push_back(std::strtod(p, &end));
    p = end;
  }
  const double expected[12] = {1, 0,      0, tip[0], 0, 1,
                               0, tip[1], 0, 0,      1, tip[2]};
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(sent[i], expected[i], 1e-3) << i;
}

// Wrong message types, bad CRCs and NaN matrices under the transform's own
// name are skipped and counted: the answer is the clean stream's.
TEST(PivotLiveTest, SkipsAndCountsMalformedMessages) {
  TempDir dir;
  const std::string source = SynthRecording(dir, 200);
  for (const std::string fault : {"wrong_type", "bad_crc", "nan"}) {
    const std::string live =
        ExpectLiveEqualsOffline(dir, source, "--fault_every=7 --fault=" + fault,
                                "--transform=StylusToReference", "");
    const std::string counted = fault == "wrong_type" ? "message type STATUS"
                                : fault == "bad_crc"  ? "bad CRC"
                                                      : "non-finite matrix";
    // synth_poses_app leaves 2 frames out: 198 frames sent, 28 faults.
    EXPECT_NE(live.find("skipped 28 messages: " + counted), std::string::npos)
        << fault << live;
  }
}

TEST(PivotLiveTest, ASilentServerTimesOut) {
  TempDir dir;
  const std::string source = SynthRecording(dir, 50);
  const LiveRun run = RunLive(
      dir, "'" + source + "' --rate_hz=100 --fault=silent --linger_seconds=3",
      "--transform=StylusToReference --timeout_seconds=1");
  EXPECT_EQ(run.live.exit_code, 1) << run.live.output();
  EXPECT_NE(run.live.err.find("stopped (timeout (no message for 1 s)) with 0 "
                              "frames"),
            std::string::npos)
      << run.live.err;
}

// igtl_replay streams with the recording's own timing (here 50 times
// faster, 1.1 s) and sends its timestamps; --record keeps them, and
// pivot_app on the record gives the live answer.
TEST(PivotLiveTest, TheRecordKeepsTheRealRecordingsTimestamps) {
  const std::string real = RealPivotRecordingDir();
  if (real.empty()) GTEST_SKIP() << "no shared real recording";
  TempDir dir;
  const std::string record = dir.path() + "/live.igs.mha";
  const LiveRun run =
      RunLive(dir, "'" + real + "' --speed=50 --linger_seconds=0",
              "--transform=StylusToTracker --target_r95_mm=0 --gate=false "
              "--format=json --record='" +
                  record + "'");
  ASSERT_EQ(run.live.exit_code, 0) << run.live.output() << run.replay;
  EXPECT_NE(run.replay.find("over 53.8 s (the recording's timing, speed 50)"),
            std::string::npos)
      << run.replay;
  const PoseRecording original = ReadPoseRecording(real);
  const PoseRecording recorded = ReadPoseRecording(record);
  ASSERT_EQ(recorded.timestamps_s.size(), original.timestamps_s.size());
  for (size_t k = 0; k < recorded.timestamps_s.size(); ++k) {
    // The header's 2^-32 s, and a double's 2.4e-7 s near 1.4e9 s.
    ASSERT_NEAR(recorded.timestamps_s[k], original.timestamps_s[k], 5e-7) << k;
  }
  const CommandResult offline = PivotApp("--poses='" + record + "'");
  ASSERT_EQ(offline.exit_code, 0) << offline.output();
  ExpectSameAnswer(run.live.out, offline.out, 1e-6);
}

// NDI ToolTracker's Frame column counts tracker frames: timed at
// --tracker_hz (here 20 s of frames 100 times faster).
TEST(PivotLiveTest, ACsvIsTimedByItsFrameNumbers) {
  const std::string ndi =
      SharedFile("/../../formats/ndi-tooltracker-two-tools.csv");
  if (ndi.empty()) GTEST_SKIP() << "no shared NDI sample";
  TempDir dir;
  const std::string record = dir.path() + "/live.igs.mha";
  const LiveRun run = RunLive(
      dir, "'" + ndi + "' --tool='Port 2' --speed=100 --linger_seconds=0",
      "--transform=StylusToTracker --target_r95_mm=0 --gate=false "
      "--format=json --record='" +
          record + "'");
  ASSERT_EQ(run.live.exit_code, 0) << run.live.output() << run.replay;
  PoseReadOptions options;
  options.tool = "Port 2";
  const PoseRecording original = ReadPoseRecording(ndi, options);
  const PoseRecording recorded = ReadPoseRecording(record);
  ASSERT_EQ(recorded.timestamps_s.size(), original.poses.size());
  for (size_t k = 0; k < original.poses.size(); ++k) {
    ASSERT_NEAR(recorded.timestamps_s[k],
                std::stod(original.frame_ids[k]) / 60.0, 1e-9)
        << k;
  }
}

TEST(PivotLiveTest, AnUntimedRecordingNeedsARate) {
  TempDir dir;
  const CommandResult run =
      RunCommand(std::string(CISCAL_IGTL_REPLAY) + " --port=0 '" +
                 SynthRecording(dir, 50) + "'");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("frame 0 has no timestamp"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("give --rate_hz"), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST(PivotLiveTest, ARefusedConnectionIsAOneLineError) {
  // Port 1 (tcpmux) has no OpenIGTLink server.
  const CommandResult run = RunCommand(std::string(CISCAL_PIVOT_LIVE) +
                                       " --igtl=127.0.0.1:1 "
                                       "--transform=StylusToTracker");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err,
            "error: cannot connect to 127.0.0.1:1 (no OpenIGTLink server "
            "there, or it refused)\n");
  EXPECT_EQ(run.out, "");
}

// A port beyond 16 bits was served modulo 2^16, and --accept_seconds=0
// waited forever: both are refused.
TEST(PivotLiveTest, TheReplayServerChecksItsPortAndWait) {
  TempDir dir;
  const std::string source = SynthRecording(dir, 50);
  for (const std::string& flag : {"--port=70000", "--accept_seconds=0"}) {
    const CommandResult run =
        RunCommand("timeout 20 " + std::string(CISCAL_IGTL_REPLAY) + " '" +
                   source + "' " + flag);
    EXPECT_EQ(run.exit_code, 1) << flag << run.output();
    EXPECT_NE(run.err.find(flag.substr(0, flag.find('='))), std::string::npos)
        << run.err;
  }
}

// --record is the only copy of the session: an --output naming the same
// file is refused before anything is received (it used to replace the
// recording with the JSON report).
TEST(PivotLiveTest, AnOutputOnTheRecordIsRefused) {
  TempDir dir;
  for (const std::string& output :
       {dir.path() + "/s.igs.mha", dir.path() + "/./s.igs.mha"}) {
    const CommandResult run = RunCommand(
        std::string(CISCAL_PIVOT_LIVE) +
        " --igtl=127.0.0.1:1 --transform=StylusToTracker --record='" +
        dir.path() + "/s.igs.mha' --output='" + output +
        "' --output_format=json");
    EXPECT_EQ(run.exit_code, 1) << run.output();
    EXPECT_NE(run.err.find("refusing to overwrite it"), std::string::npos)
        << run.err << output;
  }
}

}  // namespace
}  // namespace ciscal
