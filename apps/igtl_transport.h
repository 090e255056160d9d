#ifndef CISCAL_APPS_IGTL_TRANSPORT_H_
#define CISCAL_APPS_IGTL_TRANSPORT_H_

#include <igtlClientSocket.h>

#include <Eigen/Core>
#include <functional>
#include <string>

namespace ciscal {

// The OpenIGTLink side of pivot_live and igtl_replay, on the protocol's own
// library (libopenigtlink, protocol version 2): TRANSFORM messages in and
// out, everything else skipped. No calibration logic here (live/).

// One received message.
struct IgtlMessage {
  enum Kind {
    kTransform,  // a TRANSFORM whose body unpacked with a valid CRC
    kSkipped,    // anything else, with `problem` saying why
    kTimeout,    // nothing arrived and `keep_waiting` said stop
    kClosed,     // the peer closed the connection between messages
    kTruncated,  // it closed, stalled or broke the framing inside a message
  };
  Kind kind = kClosed;
  std::string device_name;  // e.g. "StylusToTracker"
  double timestamp_s = 0.0;
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();  // float32 sent
  std::string problem;  // kSkipped, kTruncated: e.g. "bad CRC"
};

// "HOST:PORT" -> host, port; throws InputError naming `flag` otherwise.
void ParseHostPort(const std::string& text, const std::string& flag,
                   std::string* host, int* port);

// Connects; throws InputError ("cannot connect to HOST:PORT ...") when the
// server refuses or does not exist.
igtl::ClientSocket::Pointer ConnectIgtl(const std::string& host, int port);

// The next message. Waits in steps of `poll_ms`, asking `keep_waiting`
// after each empty step whether to go on (a time limit, Ctrl-C); given up
// inside a message, the stream is cut (kTruncated).
IgtlMessage ReceiveIgtlMessage(igtl::Socket* socket, int poll_ms,
                               const std::function<bool()>& keep_waiting);

// A TRANSFORM message (float32, as the protocol sends it); with
// `corrupt_crc` one body byte is changed after packing (igtl_replay's fault
// injection). Returns false when the peer is gone.
bool SendIgtlTransform(igtl::Socket* socket, const std::string& device_name,
                       double timestamp_s, const Eigen::Matrix4d& matrix,
                       bool corrupt_crc = false);

}  // namespace ciscal

#endif  // CISCAL_APPS_IGTL_TRANSPORT_H_
