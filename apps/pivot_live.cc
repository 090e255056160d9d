// pivot_live: pivot calibration while a tracker server streams the tool's
// poses over OpenIGTLink, until the honest 95% radius is good enough; the
// calibration itself is ciscal/live/live_pivot.h, the protocol
// apps/igtl_transport.

#include <gflags/gflags.h>

#include <chrono>
#include <csignal>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "apps/app_main.h"
#include "apps/igtl_transport.h"
#include "apps/pivot_flags.h"
#include "ciscal/calib/pivot_report.h"
#include "ciscal/core/error.h"
#include "ciscal/core/json_util.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/core/pose_io_internal.h"
#include "ciscal/core/string_util.h"
#include "ciscal/live/live_pivot.h"
#include "ciscal/live/transform_composer.h"

// apps/recording_flags.cc: --transform is the transform calibrated.
DECLARE_string(transform);

DEFINE_string(igtl, "127.0.0.1:18944",
              "HOST:PORT of the OpenIGTLink server (PLUS Server, Slicer).");
DEFINE_double(target_r95_mm, ciscal::LivePivotOptions().target_r95_mm,
              "Stop when the honest 95% radii of tip and post are below this "
              "(with --min_rotation_deg of rotation); 0: no target.");
DEFINE_double(max_seconds, 120.0, "Stop after this long.");
DEFINE_int32(max_frames, 0, "Stop after this many frames (0: no limit).");
DEFINE_double(timeout_seconds, 10.0,
              "Stop when no message has arrived for this long.");
DEFINE_bool(gate, ciscal::LivePivotOptions().gate,
            "Drop still and transit frames (ciscal/live/live_pivot.h) from "
            "the estimate; by default every frame is kept, as pivot_app "
            "keeps every frame of a recording, so that the same frames give "
            "the same answer.");
DEFINE_int32(
    max_kept_frames, ciscal::LivePivotOptions().max_kept_frames,
    "Memory bound: at most this many frames are kept, thinned evenly "
    "over the stream beyond it (ciscal/live/live_pivot.h); an hour at 60 Hz "
    "keeps one frame in 16.");
DEFINE_string(format, "text", "Output: text (for people) or json.");
DEFINE_string(record, "",
              "Write the frames used, with the timestamps they arrived with, "
              "as a PLUS sequence (.igs.mha) that pivot_app --poses re-runs "
              "to the same answer.");
DEFINE_string(send_result, "",
              "Send the tip transform back to the server as a TRANSFORM "
              "message of this name (e.g. StylusTipToStylus).");

namespace ciscal {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void OnInterrupt(int) { g_interrupted = 1; }

// Why collection stopped, as "stopped_because" says it.
struct Stop {
  std::string reason;  // empty while collecting
  std::string detail;
  bool fault = false;  // the server went away or went silent: exit 3
};

// The frames used, for --record and pivot_app.
PoseRecording KeptRecording(const LivePivot& live, const std::string& source) {
  PoseRecording recording;
  recording.source = source;
  recording.format = PoseFormat::kPlus;
  recording.poses = live.kept_poses();
  recording.frame_indices = live.kept_frames();
  recording.timestamps_s = live.kept_timestamps_s();
  for (int frame : live.kept_frames()) {
    recording.frame_ids.push_back(std::to_string(frame));
  }
  return recording;
}

int Run(const std::vector<std::string>& args) {
  CheckReportCommandLine(args, FLAGS_format);
  if (FLAGS_transform.empty()) {
    throw InputError("--transform=NAME is needed, e.g. StylusToReference");
  }
  if (!(FLAGS_max_seconds > 0.0) || !(FLAGS_timeout_seconds > 0.0) ||
      FLAGS_max_frames < 0) {
    throw InputError(
        "--max_seconds and --timeout_seconds must be > 0, --max_frames >= 0");
  }
  std::string host;
  int port = 0;
  ParseHostPort(FLAGS_igtl, "--igtl", &host, &port);
  CalibrationOptions calibration = CalibrationOptionsFromFlags();
  MethodFromFlags(&calibration);
  calibration.Validate();
  // A stream of poses is a pose recording: the same method and tracker.
  LivePivotOptions options;
  options.method = &CalibrationMethod(calibration, /*pose_recording=*/true);
  options.calibration = MethodOptions(calibration, /*pose_recording=*/true);
  options.target_r95_mm = FLAGS_target_r95_mm;
  options.gate = FLAGS_gate;
  options.max_kept_frames = FLAGS_max_kept_frames;
  LivePivot live(options);
  // The record is the only copy of the session: the report must not
  // replace it.
  const std::optional<OutputRequest> output = OutputRequestFromFlags(
      FLAGS_record.empty() ? std::vector<std::string>{}
                           : std::vector<std::string>{FLAGS_record});

  igtl::ClientSocket::Pointer socket = ConnectIgtl(host, port);
  TransformComposer composer(FLAGS_transform);
  const auto start = std::chrono::steady_clock::now();
  auto last_message = start;
  const auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t)
        .count();
  };
  std::map<std::string, int> skipped;  // reason -> messages
  // A bounded map for any stream: reasons name the peer's message types.
  const auto skip = [&skipped](const std::string& reason) {
    ++skipped[skipped.size() < 32 || skipped.count(reason) ? reason
                                                           : "other reasons"];
  };
  int composed = 0;
  Stop stop;
  const auto check_limits = [&] {
    if (g_interrupted) {
      stop.reason = "interrupted";
    } else if (seconds_since(start) >= FLAGS_max_seconds) {
      stop.reason = "max_seconds";
    } else if (seconds_since(last_message) >= FLAGS_timeout_seconds) {
      stop = {"timeout",
              StringPrintf("no message for %g s", FLAGS_timeout_seconds), true};
    }
    return stop.reason.empty();
  };
  bool connected = true;
  int shown_estimates = 0;
  while (stop.reason.empty()) {
    const IgtlMessage message = ReceiveIgtlMessage(socket, 100, check_limits);
    if (message.kind == IgtlMessage::kTimeout) break;  // stop is set
    if (message.kind == IgtlMessage::kClosed) {
      stop.reason = "stream_ended";
      connected = false;
      break;
    }
    if (message.kind == IgtlMessage::kTruncated) {
      // A limit that cut the wait inside a message is the reason.
      if (stop.reason.empty())
        stop = {"connection_lost", message.problem, true};
      connected = false;
      break;
    }
    last_message = std::chrono::steady_clock::now();
    if (message.kind == IgtlMessage::kSkipped) {
      skip(message.problem);
      check_limits();
      continue;
    }
    Rigid3 pose;
    const std::string problem =
        pose_io_internal::ToRigid(message.matrix, &pose);
    if (!problem.empty()) {
      skip("matrix " + problem);
      check_limits();
      continue;
    }
    const std::optional<Rigid3> frame =
        composer.Add(message.device_name, message.timestamp_s, pose,
                     !pose_io_internal::IsIdentityPlaceholder(message.matrix));
    if (frame) {
      live.Add(*frame, composed++, message.timestamp_s);
      if (live.status().estimates != shown_estimates) {
        shown_estimates = live.status().estimates;
        std::cerr << "live     " << live.ProgressLine() << "\n";
      }
      if (live.TargetReached()) {
        stop.reason = "target_reached";
      } else if (FLAGS_max_frames > 0 && composed >= FLAGS_max_frames) {
        stop.reason = "max_frames";
      }
    }
    if (stop.reason.empty()) check_limits();
  }

  PivotRecording input;
  input.label = "tool";
  input.source = "igtl://" + host + ":" + std::to_string(port) + " (" +
                 composer.name() + ")";
  const PoseRecording kept = KeptRecording(live, input.source);
  input.poses = kept.poses;
  input.frame_numbers = kept.frame_indices;
  input.frame_ids = kept.frame_ids;
  if (!composer.ChainDescription().empty() &&
      composer.ChainDescription() != composer.name()) {
    input.notes.push_back(composer.name() + " = " +
                          composer.ChainDescription() +
                          " (composed per frame)");
  }
  const LiveStatus& status = live.status();
  input.notes.push_back(StringPrintf(
      "live: %d of %d frames kept (still %d, transit %d), %d estimates",
      status.kept, status.received, status.still, status.transit,
      status.estimates));
  if (status.thinned > 0) {
    input.notes.push_back(StringPrintf(
        "live: %d frames thinned out to bound memory (one in %d kept)",
        status.thinned, status.stride));
  }
  for (const auto& [reason, count] : skipped) {
    input.notes.push_back(
        StringPrintf("skipped %d messages: %s", count, reason.c_str()));
  }
  const std::string stopped =
      stop.reason + (stop.detail.empty() ? "" : " (" + stop.detail + ")");
  if (status.kept < 3) {
    throw InputError("stopped (" + stopped + ") with " +
                     std::to_string(status.kept) + " frames of " +
                     composer.name() + "; nothing to calibrate");
  }
  // The same entry point as pivot_app's on the frames kept.
  const PivotCalibration run = CalibratePivot(input, calibration);
  const PivotEstimate& estimate = run.estimate;
  const std::vector<JsonField> extra = {
      {"stopped_because", JsonString(stop.reason)},
      {"stopped_detail", JsonString(stop.detail)},
      {"frames_received", std::to_string(status.received)},
      {"frames_still", std::to_string(status.still)},
      {"frames_transit", std::to_string(status.transit)},
      {"frames_thinned", std::to_string(status.thinned)},
      {"target_r95_mm", JsonNumber(FLAGS_target_r95_mm)},
      {"rotation_about_tool_axes_deg", JsonArray(status.axis_rotation_deg)},
      {"rotation_hint", JsonString(status.hint)}};
  const std::string json = PivotReportJson(input, run, extra);
  if (FLAGS_format == "json") {
    std::cout << json;
  } else {
    std::cout << PivotReportText(input, run) << "stopped  " << stopped << "\n";
  }
  if (!FLAGS_record.empty()) {
    WritePlusSequence(FLAGS_record, kept, composer.name());
    std::cerr << "recorded " << kept.poses.size() << " frames to "
              << FLAGS_record << "\n";
  }
  if (output) {
    std::cerr << WriteOutput(*output, estimate.pivot.tip, estimate.pivot.rms_mm,
                             input.source, json, {});
  }
  if (!FLAGS_send_result.empty()) {
    Eigen::Matrix4d tip = Eigen::Matrix4d::Identity();
    tip.block<3, 1>(0, 3) = estimate.pivot.tip;
    const bool sent = connected && SendIgtlTransform(socket, FLAGS_send_result,
                                                     seconds_since(start), tip);
    std::cerr << (sent ? "sent     " + FLAGS_send_result + " to the server\n"
                       : "could not send " + FLAGS_send_result +
                             ": the server closed the connection\n");
  }
  socket->CloseSocket();
  return stop.fault ? 3 : 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);  // a server gone makes Send fail instead
  // No SA_RESTART: a signal also ends a wait for data at once. TERM and HUP
  // (a session manager, a closed terminal) stop collecting as Ctrl-C does,
  // so that the report and the record still come.
  struct sigaction interrupt = {};
  interrupt.sa_handler = ciscal::OnInterrupt;
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    sigaction(signal, &interrupt, nullptr);
  }
  return ciscal::AppMain(
      argc, argv,
      "Live pivot calibration from an OpenIGTLink tracker server.\n"
      "Usage: pivot_live --igtl=HOST:PORT --transform=NAME "
      "[--target_r95_mm=0.5] [--max_seconds=120]\n"
      "       [--max_frames=N] [--format=text|json] [--output=FILE] "
      "[--record=FILE.igs.mha]\n"
      "       [--send_result=NAME] [--gate=true|false] "
      "[--timeout_seconds=10]\n"
      "Exit status 3: the server went away inside a message or went "
      "silent; the report covers what arrived.",
      ciscal::Run);
}
