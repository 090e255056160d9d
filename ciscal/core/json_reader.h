#ifndef CISCAL_CORE_JSON_READER_H_
#define CISCAL_CORE_JSON_READER_H_

#include <string>
#include <utility>
#include <vector>

namespace ciscal {

// A parsed JSON value (RFC 8259), with the line it starts on for messages.
struct JsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> items;                            // kArray
  std::vector<std::pair<std::string, JsonValue>> members;  // kObject
  long long line = 0;

  // The member `key` of an object, or null when absent (or not an object).
  const JsonValue* Find(const std::string& key) const;
};

// "object", "array", ... for messages.
const char* JsonTypeName(JsonValue::Type type);

// Reads and parses `path` whole, with TextReader's checks of the file
// (size, binary, UTF-16, byte order mark). Numbers must be finite and
// within double range (ParseFiniteDouble); nesting is limited to 64 levels;
// duplicate keys are refused. Throws InputError "file:line: what was
// expected".
JsonValue ReadJsonFile(const std::string& path);

}  // namespace ciscal

#endif  // CISCAL_CORE_JSON_READER_H_
