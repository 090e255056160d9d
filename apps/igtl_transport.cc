#include "apps/igtl_transport.h"

#include <igtlMessageHeader.h>
#include <igtlTransformMessage.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <vector>

#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace {

// A body larger than this is no tracker message: the framing is broken.
constexpr int kMaxBodyBytes = 64 << 20;
constexpr double kFractionScale = 4294967296.0;  // 2^32, the timestamp's

enum class ReadResult { kDone, kTimeout, kClosed, kTruncated };

// Reads exactly `length` bytes, waiting while `keep_waiting` says so; a
// wait given up after the first byte leaves the stream cut (kTruncated).
ReadResult ReadExactly(igtl::Socket* socket, char* data, int length,
                       int poll_ms, const std::function<bool()>& keep_waiting) {
  socket->SetReceiveTimeout(poll_ms);
  int got = 0;
  while (got < length) {
    const int n = socket->Receive(data + got, length - got, /*readFully=*/0);
    if (n > 0) {
      got += n;
    } else if (n == 0) {
      return got == 0 ? ReadResult::kClosed : ReadResult::kTruncated;
    } else if (!keep_waiting()) {
      return got == 0 ? ReadResult::kTimeout : ReadResult::kTruncated;
    }
  }
  return ReadResult::kDone;
}

IgtlMessage Ended(ReadResult result, const std::string& where) {
  IgtlMessage message;
  message.kind = result == ReadResult::kTimeout  ? IgtlMessage::kTimeout
                 : result == ReadResult::kClosed ? IgtlMessage::kClosed
                                                 : IgtlMessage::kTruncated;
  if (message.kind == IgtlMessage::kTruncated) {
    message.problem = "the stream stopped inside a message's " + where;
  }
  return message;
}

}  // namespace

void ParseHostPort(const std::string& text, const std::string& flag,
                   std::string* host, int* port) {
  const size_t colon = text.rfind(':');
  uint64_t value = 0;
  if (colon == std::string::npos || colon == 0 ||
      !ParseUnsignedInteger(text.substr(colon + 1), &value) || value == 0 ||
      value > 65535) {
    throw InputError(flag + " must be HOST:PORT (port 1-65535), got \"" + text +
                     "\"");
  }
  *host = text.substr(0, colon);
  *port = static_cast<int>(value);
}

igtl::ClientSocket::Pointer ConnectIgtl(const std::string& host, int port) {
  igtl::ClientSocket::Pointer socket = igtl::ClientSocket::New();
  // The library prints its own multi-line "Debug: ..." on std::cerr; the
  // user gets the one line below instead.
  std::ostringstream library_message;
  std::streambuf* const cerr_buffer = std::cerr.rdbuf(library_message.rdbuf());
  const int connected = socket->ConnectToServer(host.c_str(), port);
  std::cerr.rdbuf(cerr_buffer);
  if (connected != 0) {
    throw InputError("cannot connect to " + host + ":" + std::to_string(port) +
                     " (no OpenIGTLink server there, or it refused)");
  }
  return socket;
}

IgtlMessage ReceiveIgtlMessage(igtl::Socket* socket, int poll_ms,
                               const std::function<bool()>& keep_waiting) {
  igtl::MessageHeader::Pointer header = igtl::MessageHeader::New();
  header->InitPack();
  ReadResult result =
      ReadExactly(socket, static_cast<char*>(header->GetPackPointer()),
                  header->GetPackSize(), poll_ms, keep_waiting);
  if (result != ReadResult::kDone) return Ended(result, "header");
  header->Unpack();
  IgtlMessage message;
  message.device_name = header->GetDeviceName();
  unsigned int sec = 0, frac = 0;
  header->GetTimeStamp(&sec, &frac);
  message.timestamp_s = sec + frac / kFractionScale;
  const int body_size = header->GetBodySizeToRead();
  if (body_size < 0 || body_size > kMaxBodyBytes) {
    message.kind = IgtlMessage::kTruncated;
    message.problem = "a header announcing a body of " +
                      std::to_string(body_size) + " bytes (broken framing)";
    return message;
  }
  const std::string type = header->GetDeviceType();
  igtl::TransformMessage::Pointer transform = igtl::TransformMessage::New();
  transform->SetMessageHeader(header);
  transform->AllocatePack();
  if (type != "TRANSFORM" || transform->GetPackBodySize() != body_size) {
    std::vector<char> body(body_size);
    result = ReadExactly(socket, body.data(), body_size, poll_ms, keep_waiting);
    if (result != ReadResult::kDone && body_size > 0) {
      return Ended(ReadResult::kTruncated, "body");
    }
    message.kind = IgtlMessage::kSkipped;
    message.problem =
        type != "TRANSFORM"
            ? "message type " + type
            : "TRANSFORM body of " + std::to_string(body_size) + " bytes";
    return message;
  }
  result =
      ReadExactly(socket, static_cast<char*>(transform->GetPackBodyPointer()),
                  body_size, poll_ms, keep_waiting);
  if (result != ReadResult::kDone) return Ended(ReadResult::kTruncated, "body");
  if (!(transform->Unpack(/*crccheck=*/1) & igtl::MessageHeader::UNPACK_BODY)) {
    message.kind = IgtlMessage::kSkipped;
    message.problem = "bad CRC";
    return message;
  }
  igtl::Matrix4x4 m;
  transform->GetMatrix(m);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) message.matrix(i, j) = m[i][j];
  }
  if (!message.matrix.allFinite()) {
    message.kind = IgtlMessage::kSkipped;
    message.problem = "non-finite matrix";
    return message;
  }
  message.kind = IgtlMessage::kTransform;
  return message;
}

bool SendIgtlTransform(igtl::Socket* socket, const std::string& device_name,
                       double timestamp_s, const Eigen::Matrix4d& matrix,
                       bool corrupt_crc) {
  igtl::TransformMessage::Pointer message = igtl::TransformMessage::New();
  message->SetDeviceName(device_name.c_str());
  const double sec = std::floor(timestamp_s);
  message->SetTimeStamp(
      static_cast<unsigned int>(sec),
      static_cast<unsigned int>(
          std::min((timestamp_s - sec) * kFractionScale, kFractionScale - 1)));
  igtl::Matrix4x4 m;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m[i][j] = static_cast<float>(matrix(i, j));
  }
  message->SetMatrix(m);
  message->Pack();
  if (corrupt_crc) static_cast<char*>(message->GetPackBodyPointer())[0] ^= 1;
  return socket->Send(message->GetPackPointer(), message->GetPackSize()) != 0;
}

}  // namespace ciscal
