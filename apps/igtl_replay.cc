// igtl_replay: serves a pose recording as an OpenIGTLink tracker server
// does (PLUS Server), for pivot_live's tests and demos: TRANSFORM messages
// named by transform, the transforms of one frame with one timestamp, at
// --rate_hz. It can inject the faults pivot_live must survive, and prints
// the TRANSFORM messages its client sends back (pivot_live --send_result).

#include <gflags/gflags.h>
#include <igtlServerSocket.h>
#include <igtlStatusMessage.h>
#include <igtlTransformMessage.h>

#include <algorithm>
#include <chrono>
#include <cmath>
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
DEFINE_double(rate_hz, 30.0, "Frames per second streamed.");
DEFINE_string(pose_format, "auto",
              "Format of FILE: auto, matrices, plus, csv.");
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
              "for messages from the client (it may close first).");

namespace ciscal {
namespace {

struct Stream {
  std::string name;
  std::map<int, Eigen::Matrix4d> frames;  // frame index -> matrix
};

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
    for (size_t k = 0; k < recording.poses.size(); ++k) {
      stream.frames[recording.frame_indices[k]] = recording.poses[k].matrix();
    }
    streams.push_back(stream);
  }
  return streams;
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
  const std::vector<std::string> faults = {"none", "wrong_type", "bad_crc",
                                           "nan",  "truncate",   "silent"};
  if (std::find(faults.begin(), faults.end(), FLAGS_fault) == faults.end()) {
    throw InputError("unknown --fault \"" + FLAGS_fault +
                     "\"; valid: " + Join(faults));
  }
  if (!(FLAGS_rate_hz > 0.0) || FLAGS_fault_every < 1) {
    throw InputError("--rate_hz must be > 0 and --fault_every >= 1");
  }
  const std::vector<Stream> streams = ReadStreams(args[0]);
  std::map<int, std::vector<const Stream*>> frames;
  for (const Stream& stream : streams) {
    for (const auto& entry : stream.frames) {
      frames[entry.first].push_back(&stream);
    }
  }
  igtl::ServerSocket::Pointer server = igtl::ServerSocket::New();
  if (server->CreateServer(FLAGS_port) < 0) {
    throw InputError("cannot listen on port " + std::to_string(FLAGS_port));
  }
  std::cout << "igtl_replay: serving " << frames.size() << " frames of "
            << args[0] << " on port " << server->GetServerPort() << std::endl;
  igtl::ClientSocket::Pointer client = server->WaitForConnection(
      static_cast<unsigned long>(FLAGS_accept_seconds * 1000));
  if (!client) throw InputError("no client connected");

  // What the client sends back, printed as it arrives.
  std::mutex print;
  std::thread reader([&] {
    for (;;) {
      const IgtlMessage message =
          ReceiveIgtlMessage(client, 100, [] { return true; });
      if (message.kind != IgtlMessage::kTransform &&
          message.kind != IgtlMessage::kSkipped) {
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

  const auto period = std::chrono::duration<double>(1.0 / FLAGS_rate_hz);
  const auto start = std::chrono::steady_clock::now();
  int sent = 0;
  bool connected = FLAGS_fault != "silent";
  for (auto frame = frames.begin(); connected && frame != frames.end();
       ++frame) {
    std::this_thread::sleep_until(start + sent * period);
    const double timestamp_s = sent / FLAGS_rate_hz;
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
      connected = connected &&
                  SendIgtlTransform(client, frame->second[0]->name,
                                    timestamp_s + 0.5 / FLAGS_rate_hz, matrix,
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
    std::this_thread::sleep_for(
        std::chrono::duration<double>(FLAGS_linger_seconds));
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
      "Usage: igtl_replay FILE [--port=P] [--rate_hz=R] "
      "[--transforms=A,B] [--name=NAME]\n"
      "       [--fault=none|wrong_type|bad_crc|nan|truncate|silent "
      "[--fault_every=N]]",
      ciscal::Run);
}
