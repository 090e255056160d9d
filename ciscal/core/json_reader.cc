#include "ciscal/core/json_reader.h"

#include "ciscal/core/error.h"
#include "ciscal/core/text_reader.h"

namespace ciscal {
namespace {

constexpr int kMaxDepth = 64;

class JsonParser {
 public:
  JsonParser(std::string path, std::string text)
      : path_(std::move(path)), text_(std::move(text)) {}

  JsonValue ParseDocument() {
    SkipSpace();
    if (pos_ >= text_.size()) Fail("the file is empty; expected a JSON value");
    JsonValue value = ParseValue(0);
    SkipSpace();
    if (pos_ < text_.size()) {
      Fail("expected the end of the JSON document, found " + Rest());
    }
    return value;
  }

 private:
  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(PathForMessage(path_) + ":" + std::to_string(line_) +
                     ": " + message);
  }

  std::string Rest() const {
    return pos_ >= text_.size() ? std::string("the end of the file")
                                : QuoteForMessage(text_.substr(pos_, 20));
  }

  void SkipSpace() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (c != ' ' && c != '\t' && c != '\r') {
        return;
      }
      ++pos_;
    }
  }

  void Expect(char c, const std::string& context) {
    SkipSpace();
    if (pos_ >= text_.size() || text_[pos_] != c) {
      Fail(std::string("expected '") + c + "' " + context + ", found " +
           Rest());
    }
    ++pos_;
  }

  bool Consume(const char* word) {
    const std::string w(word);
    if (text_.compare(pos_, w.size(), w) != 0) return false;
    pos_ += w.size();
    return true;
  }

  // After an opening bracket: `item` per element, separated by commas,
  // until `close`.
  template <typename Item>
  void ParseSequence(char close, const std::string& where, const Item& item) {
    ++pos_;
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == close) {
      ++pos_;
      return;
    }
    while (true) {
      item();
      SkipSpace();
      if (pos_ >= text_.size() || text_[pos_] != ',') break;
      ++pos_;
    }
    Expect(close, "or ',' " + where);
  }

  JsonValue ParseValue(int depth) {
    if (depth > kMaxDepth) {
      Fail("JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
    }
    SkipSpace();
    JsonValue value;
    value.line = line_;
    if (pos_ >= text_.size())
      Fail("expected a JSON value, found the end of the file");
    const char c = text_[pos_];
    if (c == '{') {
      value.type = JsonValue::Type::kObject;
      ParseSequence('}', "in an object", [&] {
        SkipSpace();
        if (pos_ >= text_.size() || text_[pos_] != '"') {
          Fail("expected a member name in quotes, found " + Rest());
        }
        std::string key = ParseString();
        if (value.Find(key) != nullptr) {
          Fail("duplicate key " + QuoteForMessage(key) +
               "; expected each once");
        }
        Expect(':', "after a member name");
        JsonValue member = ParseValue(depth + 1);
        value.members.emplace_back(std::move(key), std::move(member));
      });
      return value;
    }
    if (c == '[') {
      value.type = JsonValue::Type::kArray;
      ParseSequence(']', "in an array",
                    [&] { value.items.push_back(ParseValue(depth + 1)); });
      return value;
    }
    if (c == '"') {
      value.type = JsonValue::Type::kString;
      value.string = ParseString();
      return value;
    }
    if (Consume("true") || Consume("false")) {
      value.type = JsonValue::Type::kBool;
      value.boolean = text_[pos_ - 1] == 'e' && text_[pos_ - 2] == 'u';
      return value;
    }
    if (Consume("null")) return value;
    if (c == '-' || (c >= '0' && c <= '9')) {
      const size_t begin = pos_;
      while (pos_ < text_.size() &&
             std::string("+-.eE0123456789").find(text_[pos_]) !=
                 std::string::npos) {
        ++pos_;
      }
      const std::string token = text_.substr(begin, pos_ - begin);
      value.type = JsonValue::Type::kNumber;
      if (!ParseFiniteDouble(token, &value.number)) {
        Fail("expected a finite number, found " + QuoteForMessage(token, 40));
      }
      return value;
    }
    Fail("expected a JSON value, found " + Rest());
  }

  // A string literal; \uXXXX escapes are kept as UTF-8.
  std::string ParseString() {
    ++pos_;  // the opening quote
    std::string out;
    while (true) {
      if (pos_ >= text_.size() || text_[pos_] == '\n') {
        Fail("unterminated string; expected a closing '\"'");
      }
      const char c = text_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) {
        Fail("control character in a string; expected it escaped");
      }
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= text_.size()) Fail("unterminated escape in a string");
      const char e = text_[pos_++];
      const std::string simple = "\"\\/bfnrt";
      const std::string meaning = "\"\\/\b\f\n\r\t";
      if (simple.find(e) != std::string::npos) {
        out += meaning[simple.find(e)];
      } else if (e == 'u') {
        AppendUtf8(ParseHex4(), &out);
      } else {
        Fail(std::string("unknown escape \\") +
             QuoteForMessage(std::string(1, e)) + " in a string");
      }
    }
  }

  unsigned ParseHex4() {
    if (pos_ + 4 > text_.size()) Fail("expected 4 hex digits after \\u");
    unsigned code = 0;
    for (int i = 0; i < 4; ++i) {
      const char h = text_[pos_++];
      code <<= 4;
      if (h >= '0' && h <= '9') {
        code |= h - '0';
      } else if (h >= 'a' && h <= 'f') {
        code |= h - 'a' + 10;
      } else if (h >= 'A' && h <= 'F') {
        code |= h - 'A' + 10;
      } else {
        Fail("expected 4 hex digits after \\u");
      }
    }
    return code;
  }

  // Surrogates are not paired: labels outside the BMP are rare and are kept
  // as their two code units.
  static void AppendUtf8(unsigned code, std::string* out) {
    if (code < 0x80) {
      *out += static_cast<char>(code);
    } else if (code < 0x800) {
      *out += static_cast<char>(0xC0 | (code >> 6));
      *out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      *out += static_cast<char>(0xE0 | (code >> 12));
      *out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }

  std::string path_;
  std::string text_;
  size_t pos_ = 0;
  long long line_ = 1;
};

}  // namespace

const JsonValue* JsonValue::Find(const std::string& key) const {
  for (const auto& [name, value] : members) {
    if (name == key) return &value;
  }
  return nullptr;
}

const char* JsonTypeName(JsonValue::Type type) {
  switch (type) {
    case JsonValue::Type::kNull:
      return "null";
    case JsonValue::Type::kBool:
      return "a boolean";
    case JsonValue::Type::kNumber:
      return "a number";
    case JsonValue::Type::kString:
      return "a string";
    case JsonValue::Type::kArray:
      return "an array";
    case JsonValue::Type::kObject:
      return "an object";
  }
  return "?";
}

JsonValue ReadJsonFile(const std::string& path) {
  // TextReader checks the file and splits its lines (any line end).
  TextReader reader(path);
  std::string text, line;
  while (reader.NextLine(&line)) text += line + "\n";
  return JsonParser(path, std::move(text)).ParseDocument();
}

}  // namespace ciscal
