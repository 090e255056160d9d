// igtl_replay: serves a pose recording as an OpenIGTLink tracker server
// does (PLUS Server), for pivot_live's tests and demos: TRANSFORM messages
// named by transform, the transforms of one frame with one timestamp, with
// the recording's own timing (PLUS's Timestamp fields, scikit-surgery's
// nanosecond file names, a CSV's Frame column at --tracker_hz) or at
// --rate_hz, and those timestamps in the messages' headers. It can inject
// the faults pivot_live must survive, and prints the TRANSFORM messages its
// client sends back (pivot_live --send_result).

#include <gflags/gflags.h>
#include <igtlServerSocket.h>
#include <igtlStatusMessage.h>
#include <igtlTransformMessage.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <iostream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "apps/app_main.h"
#include "apps/igtl_transport.h"
#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/core/string_util.h"
#include "ciscal/core/text_reader.h"

DEFINE_int32(port, 18944,
             "TCP port to listen on (0: any free port; the port is printed "
             "first).");
DEFINE_double(rate_hz, 0.0,
              "Frames per second streamed, frame k timed k / rate_hz; 0: with "
              "the recording's own timestamps.");
DEFINE_double(speed, 1.0,
              "Plays the timing this many times faster (the timestamps sent "
              "stay the recording's).");
DEFINE_double(tracker_hz, 60.0,
              "CSV recordings: the tracker's frame rate, which times each row "
              "by its Frame number (NDI ToolTracker counts tracker frames; "
              "Polaris Spectra runs at 60 Hz).");
DEFINE_string(pose_format, "auto",
              ciscal::HelpText("Format of FILE: " + ciscal::PoseFormatNames() +
                               " (auto: from the path)."));
DEFINE_string(transforms, "",
              "PLUS files: the stored transforms to stream, comma-separated "
              "(e.g. StylusToTracker,ReferenceToTracker); empty: the file's "
              "only one.");
DEFINE_string(name, "StylusToTracker",
              "Device name of the poses of a matrix or CSV recording.");
DEFINE_string(tool, "", "NDI ToolTracker CSV: the tool to stream.");
DEFINE_string(fault, "none",
              "Fault to inject: none; wrong_type, bad_crc, nan (an extra bad "
              "message after every --fault_every frames, carrying the first "
              "transform's name); truncate (after --fault_every frames, half "
              "a message, then the connection closes); silent (send "
              "nothing, hold the connection for --linger_seconds).");
DEFINE_int32(fault_every, 10, "Frames between injected faults.");
DEFINE_double(accept_seconds, 60.0, "How long to wait for the client.");
DEFINE_double(linger_seconds, 5.0,
              "After the last frame, how long to keep the connection open "
              "for messages from the client (it ends early when the client "
              "closes).");

namespace ciscal {
namespace {

struct Stream {
  std::string name;
  std::map<int, Eigen::Matrix4d> frames;  // frame index -> matrix
  std::map<int, double> times_s;          // frame index -> its timestamp
};

// The recording's time of each pose, empty when it has none.
std::vector<double> RecordingTimes(const PoseRecording& recording) {
  if (recording.format != PoseFormat::kCsv) return recording.timestamps_s;
  std::vector<double> times;
  for (const std::string& id : recording.frame_ids) {
    uint64_t frame = 0;
    if (!ParseUnsignedInteger(id, &frame)) return {};
    times.push_back(frame / FLAGS_tracker_hz);
  }
  return times;
}

std::vector<Stream> ReadStreams(const std::string& path) {
  PoseReadOptions options;
  options.format = ParsePoseFormat(FLAGS_pose_format);
  options.tool = FLAGS_tool;
  std::vector<std::string> names = SplitAndTrim(FLAGS_transforms, ',');
  if (FLAGS_transforms.empty()) names = {""};
  std::vector<Stream> streams;
  for (const std::string& name : names) {
    options.transform_name = name;
    const PoseRecording recording = ReadPoseRecording(path, options);
    Stream stream;
    stream.name = recording.format == PoseFormat::kPlus
                      ? recording.transform_name
                      : FLAGS_name;
    const std::vector<double> times = RecordingTimes(recording);
    for (size_t k = 0; k < recording.poses.size(); ++k) {
      stream.frames[recording.frame_indices[k]] = recording.poses[k].matrix();
      if (!times.empty()) stream.times_s[recording.frame_indices[k]] = times[k];
    }
    streams.push_back(stream);
  }
  return streams;
}

// Each frame's timestamp: k / --rate_hz, or the recording's, which must
// increase.
std::map<int, double> FrameTimes(
    const std::string& path,
    const std::map<int, std::vector<const Stream*>>& frames) {
  std::map<int, double> times;
  for (const auto& [frame, streams] : frames) {
    if (FLAGS_rate_hz > 0.0) {
      const double k = static_cast<double>(times.size());
      times[frame] = k / FLAGS_rate_hz;
      continue;
    }
    const auto time = streams[0]->times_s.find(frame);
    if (time == streams[0]->times_s.end()) {
      throw InputError(path + ": frame " + std::to_string(frame) +
                       " has no timestamp (a PLUS Timestamp, a nanosecond "
                       "file name or a CSV Frame number); give --rate_hz");
    }
    if (!times.empty() && !(time->second > times.rbegin()->second)) {
      throw InputError(path + ": the timestamps do not increase at frame " +
                       std::to_string(frame) +
                       StringPrintf(" (%.6f s after %.6f s); give --rate_hz",
                                    time->second, times.rbegin()->second));
    }
    times[frame] = time->second;
  }
  return times;
}

bool SendStatus(igtl::Socket* socket, const std::string& name) {
  igtl::StatusMessage::Pointer status = igtl::StatusMessage::New();
  status->SetDeviceName(name.c_str());
  status->SetCode(igtl::StatusMessage::STATUS_OK);
  status->SetStatusString("injected: not a TRANSFORM");
  status->Pack();
  return socket->Send(status->GetPackPointer(), status->GetPackSize()) != 0;
}

int Run(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    throw InputError("expected one recording FILE (see --help)");
  }
  // A port beyond 16 bits was served modulo 2^16; 0 s of waiting waited
  // forever.
  CheckFlagRange("port", FLAGS_port, 0, 65535);
  CheckFlagRange("accept_seconds", FLAGS_accept_seconds, 0.001, 86400.0);
  const std::vector<std::string> faults = {"none", "wrong_type", "bad_crc",
                                           "nan",  "truncate",   "silent"};
  if (std::find(faults.begin(), faults.end(), FLAGS_fault) == faults.end()) {
    throw InputError("unknown --fault \"" + FLAGS_fault +
                     "\"; valid: " + Join(faults));
  }
  if (!(FLAGS_rate_hz >= 0.0) || !(FLAGS_speed > 0.0) ||
      !(FLAGS_tracker_hz > 0.0) || FLAGS_fault_every < 1) {
    throw InputError(
        "--rate_hz must be >= 0, --speed and --tracker_hz > 0, "
        "--fault_every >= 1");
  }
  const std::vector<Stream> streams = ReadStreams(args[0]);
  std::map<int, std::vector<const Stream*>> frames;
  for (const Stream& stream : streams) {
    for (const auto& entry : stream.frames) {
      frames[entry.first].push_back(&stream);
    }
  }
  if (frames.empty()) throw InputError(args[0] + ": no frame to stream");
  const std::map<int, double> times = FrameTimes(args[0], frames);
  const double first_s = times.begin()->second;
  igtl::ServerSocket::Pointer server = igtl::ServerSocket::New();
  if (server->CreateServer(FLAGS_port) < 0) {
    throw InputError("cannot listen on port " + std::to_string(FLAGS_port));
  }
  std::cout << "igtl_replay: serving " << frames.size() << " frames of "
            << args[0]
            << StringPrintf(
                   " over %.3g s (%s, speed %g)",
                   times.rbegin()->second - first_s,
                   FLAGS_rate_hz > 0.0 ? "--rate_hz" : "the recording's timing",
                   FLAGS_speed)
            << " on port " << server->GetServerPort() << std::endl;
  igtl::ClientSocket::Pointer client = server->WaitForConnection(
      static_cast<unsigned long>(FLAGS_accept_seconds * 1000));
  if (!client) throw InputError("no client connected");

  // What the client sends back, printed as it arrives; `client_gone` ends
  // the linger early.
  std::mutex print;
  std::condition_variable client_gone;
  bool reader_done = false;
  std::thread reader([&] {
    for (;;) {
      const IgtlMessage message =
          ReceiveIgtlMessage(client, 100, [] { return true; });
      if (message.kind != IgtlMessage::kTransform &&
          message.kind != IgtlMessage::kSkipped) {
        const std::lock_guard<std::mutex> lock(print);
        reader_done = true;
        client_gone.notify_all();
        return;
      }
      if (message.kind == IgtlMessage::kTransform) {
        const std::lock_guard<std::mutex> lock(print);
        std::cout << "received TRANSFORM " << message.device_name << ":";
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 4; ++j) {
            std::cout << StringPrintf(" %.4f", message.matrix(i, j));
          }
        }
        std::cout << std::endl;
      }
    }
  });

  const auto start = std::chrono::steady_clock::now();
  int sent = 0;
  bool connected = FLAGS_fault != "silent";
  for (auto frame = frames.begin(); connected && frame != frames.end();
       ++frame) {
    const double timestamp_s = times.at(frame->first);
    std::this_thread::sleep_until(
        start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>((timestamp_s - first_s) /
                                                  FLAGS_speed)));
    for (const Stream* stream : frame->second) {
      connected =
          connected && SendIgtlTransform(client, stream->name, timestamp_s,
                                         stream->frames.at(frame->first));
    }
    ++sent;
    if (sent % FLAGS_fault_every != 0 || FLAGS_fault == "none") continue;
    const std::string& name = streams[0].name;
    if (FLAGS_fault == "wrong_type") {
      connected = connected && SendStatus(client, name);
    } else if (FLAGS_fault == "bad_crc" || FLAGS_fault == "nan") {
      // A pose 100 mm off, between two frames: taken, it would be a frame
      // of its own and move the answer.
      Eigen::Matrix4d matrix = frame->second[0]->frames.at(frame->first);
      matrix(0, 3) = FLAGS_fault == "nan" ? NAN : matrix(0, 3) + 100.0;
      const auto next = std::next(frame);
      const double between_s =
          next == frames.end() ? timestamp_s + 1e-3
                               : 0.5 * (timestamp_s + times.at(next->first));
      connected =
          connected &&
          SendIgtlTransform(client, frame->second[0]->name, between_s, matrix,
                            /*corrupt_crc=*/FLAGS_fault == "bad_crc");
    } else if (FLAGS_fault == "truncate") {
      igtl::TransformMessage::Pointer half = igtl::TransformMessage::New();
      half->SetDeviceName(name.c_str());
      half->Pack();
      client->Send(half->GetPackPointer(), half->GetPackSize() / 2);
      break;
    }
  }
  {
    const std::lock_guard<std::mutex> lock(print);
    std::cout << "igtl_replay: sent " << sent << " frames"
              << (connected ? "" : " (client gone)") << std::endl;
  }
  if (FLAGS_fault != "truncate") {
    std::unique_lock<std::mutex> lock(print);
    client_gone.wait_for(lock,
                         std::chrono::duration<double>(FLAGS_linger_seconds),
                         [&] { return reader_done; });
  }
  client->CloseSocket();
  reader.join();
  return 0;
}

}  // namespace
}  // namespace ciscal

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);  // a client gone makes Send fail instead
  return ciscal::AppMain(
      argc, argv,
      "Serves a pose recording as OpenIGTLink TRANSFORM messages.\n"
      "Usage: igtl_replay FILE [--port=P] [--rate_hz=R | --speed=S] "
      "[--transforms=A,B] [--name=NAME]\n"
      "       [--fault=none|wrong_type|bad_crc|nan|truncate|silent "
      "[--fault_every=N]]",
      ciscal::Run);
}
