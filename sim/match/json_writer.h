// A small JSON writer for the match's records: a full match writes some 12 000 state records,
// and building a nlohmann tree for each would cost more than the rest of the log machinery
// together. Keys come out in the order written and numbers through std::to_chars, so the bytes
// depend on nothing but the values. Used by the records' codec (record_json.h) for the log and
// the WebSocket alike.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

namespace huddle::sim::match {

// Decimal places of the rounded quantities (match_log.h): 0.1 mm, 0.1 mrad, 1 µs.
inline constexpr int kPositionDecimals = 4;
inline constexpr int kAngleDecimals = 4;
inline constexpr int kTimeDecimals = 6;

// Appends JSON to a string. Commas are placed by the nesting level's `first` flag; a key
// suppresses the comma of the value that follows it. It writes through a cursor into the
// string, grown ahead (a state record is some 1.4 kB of small pieces, and push_back/append's
// bookkeeping per piece cost as much as the formatting). The string's bytes past the cursor are
// room, not text: finish() trims the string to what was written, and must be called before the
// string is read; a line buffer that is overwritten line after line (overwrite()) is read
// through written() instead and keeps its size, so that its room is not zeroed for every line.
class JsonWriter {
 public:
  explicit JsonWriter(std::string& out) : JsonWriter(out, out.size()) {}
  static JsonWriter overwrite(std::string& buffer) { return JsonWriter(buffer, 0); }
  JsonWriter(const JsonWriter&) = delete;
  JsonWriter& operator=(const JsonWriter&) = delete;

  std::string& finish() {
    out_.resize(static_cast<std::size_t>(p_ - out_.data()));
    p_ = end_ = nullptr;
    return out_;
  }
  std::string_view written() const {
    return std::string_view(out_.data(), static_cast<std::size_t>(p_ - out_.data()));
  }

  JsonWriter& begin_object() { return open('{'); }
  JsonWriter& end_object() { return close('}'); }
  JsonWriter& begin_array() { return open('['); }
  JsonWriter& end_array() { return close(']'); }

  JsonWriter& key(std::string_view name) {
    comma();
    quoted(name);
    put(':');
    after_key_ = true;
    return *this;
  }
  // A key written in this file: an identifier, nothing to escape, its length known here.
  template <std::size_t N>
  JsonWriter& key(const char (&name)[N]) {
    comma();
    constexpr std::size_t n = N - 1;
    if (static_cast<std::size_t>(end_ - p_) < n + 3) grow(n + 3);
    *p_++ = '"';
    std::memcpy(p_, name, n);
    p_ += n;
    *p_++ = '"';
    *p_++ = ':';
    after_key_ = true;
    return *this;
  }

  JsonWriter& null() {
    comma();
    put("null");
    return *this;
  }
  JsonWriter& boolean(bool value) {
    comma();
    put(value ? "true" : "false");
    return *this;
  }
  JsonWriter& integer(std::int64_t value) {
    comma();
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    put(buffer, result.ptr);
    return *this;
  }
  JsonWriter& unsigned_integer(std::uint64_t value) {
    comma();
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    put(buffer, result.ptr);
    return *this;
  }
  // The shortest text that reads back as the same double; null for a non-finite value.
  JsonWriter& number(double value) {
    comma();
    if (!std::isfinite(value)) {
      put("null");
      return *this;
    }
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    put(buffer, result.ptr);
    return *this;
  }
  // Rounded to `decimals` places (0..6; halves away from zero), trailing zeros dropped, never
  // "-0". Formatted from the rounded integer: a state record holds some 60 such numbers, and
  // this is several times faster than to_chars' fixed format.
  JsonWriter& fixed(double value, int decimals) {
    comma();
    if (!std::isfinite(value)) {
      put("null");
      return *this;
    }
    static constexpr std::int64_t kPowers[] = {1, 10, 100, 1000, 10000, 100000, 1000000};
    const std::int64_t unit = kPowers[decimals];
    const double scaled = value * static_cast<double>(unit);
    if (!(std::abs(scaled) < 9.0e15)) return number_unchecked(value);  // beyond exact integers
    std::int64_t n = std::llround(scaled);
    if (n < 0) {
      put('-');
      n = -n;
    } else if (n == 0) {
      put('0');
      return *this;
    }
    char buffer[24];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, n / unit);
    put(buffer, result.ptr);
    std::int64_t fraction = n % unit;
    if (fraction != 0) {
      int digits = decimals;
      while (fraction % 10 == 0) {
        fraction /= 10;
        --digits;
      }
      char text[8];
      for (int i = digits - 1; i >= 0; --i) {
        text[i] = static_cast<char>('0' + fraction % 10);
        fraction /= 10;
      }
      put('.');
      put(text, static_cast<std::size_t>(digits));
    }
    return *this;
  }
  JsonWriter& string(std::string_view value) {
    comma();
    quoted(value);
    return *this;
  }
  // A value already formatted as JSON (the header's configuration object).
  JsonWriter& raw(std::string_view json) {
    comma();
    put(json);
    return *this;
  }

  JsonWriter& time(double seconds) { return fixed(seconds, kTimeDecimals); }
  JsonWriter& position(double metres) { return fixed(metres, kPositionDecimals); }
  JsonWriter& point(double x, double y) {
    begin_array();
    position(x);
    position(y);
    return end_array();
  }
  JsonWriter& pose(double x, double y, double heading) {
    begin_array();
    position(x);
    position(y);
    fixed(heading, kAngleDecimals);
    return end_array();
  }

 private:
  // Writes from byte `from` of `out` on.
  JsonWriter(std::string& out, std::size_t from) : out_(out) {
    if (out_.size() < from + kInitialRoom) out_.resize(from + kInitialRoom);
    p_ = out_.data() + from;
    end_ = out_.data() + out_.size();
  }

  JsonWriter& open(char bracket) {
    comma();
    put(bracket);
    first_[++depth_] = true;
    return *this;
  }
  JsonWriter& close(char bracket) {
    put(bracket);
    --depth_;
    return *this;
  }
  JsonWriter& number_unchecked(double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    put(buffer, result.ptr);
    return *this;
  }

  void comma() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (depth_ > 0) {
      if (!first_[depth_]) put(',');
      first_[depth_] = false;
    }
  }

  // Nothing to escape or check: printable ASCII without quotes or backslashes.
  static bool plain(std::string_view text) {
    for (char c : text) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\' || u < 0x20 || u >= 0x80) return false;
    }
    return true;
  }

  // The length of the well-formed UTF-8 sequence that starts `text`, or 0 when it is not one
  // (a stray continuation byte, a sequence cut short, an overlong or surrogate encoding).
  static std::size_t utf8_length(std::string_view text) {
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
    const unsigned char lead = byte(0);
    std::size_t n = 0;
    unsigned char low = 0x80;
    unsigned char high = 0xBF;  // the range of the second byte
    if (lead >= 0xC2 && lead <= 0xDF) {
      n = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      n = 3;
      if (lead == 0xE0) low = 0xA0;
      if (lead == 0xED) high = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      n = 4;
      if (lead == 0xF0) low = 0x90;
      if (lead == 0xF4) high = 0x8F;
    } else {
      return 0;
    }
    if (text.size() < n || byte(1) < low || byte(1) > high) return 0;
    for (std::size_t i = 2; i < n; ++i) {
      if ((byte(i) & 0xC0) != 0x80) return 0;
    }
    return n;
  }

  // Escapes what JSON needs escaped. Bytes that are not UTF-8 (a file name from the command
  // line may hold any) become U+FFFD, so that every line and message is valid JSON text: a
  // browser drops a WebSocket whose text frame is not UTF-8.
  void quoted(std::string_view text) {
    put('"');
    if (plain(text)) {  // names and keys: nothing to escape
      put(text);
      put('"');
      return;
    }
    for (std::size_t i = 0; i < text.size();) {
      const char c = text[i];
      const auto u = static_cast<unsigned char>(c);
      if (u >= 0x80) {
        const std::size_t n = utf8_length(text.substr(i));
        if (n == 0) {
          put("\xEF\xBF\xBD");
          ++i;
        } else {
          put(text.data() + i, n);
          i += n;
        }
        continue;
      }
      ++i;
      switch (c) {
        case '"':
          put("\\\"");
          break;
        case '\\':
          put("\\\\");
          break;
        case '\n':
          put("\\n");
          break;
        case '\r':
          put("\\r");
          break;
        case '\t':
          put("\\t");
          break;
        default:
          if (u < 0x20) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\u%04x", u);
            put(escaped);
          } else {
            put(c);
          }
      }
    }
    put('"');
  }

  [[gnu::always_inline]] void put(char c) {
    if (p_ == end_) grow(1);
    *p_++ = c;
  }
  [[gnu::always_inline]] void put(const char* text, std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n) grow(n);
    std::memcpy(p_, text, n);
    p_ += n;
  }
  void put(const char* first, const char* last) {
    put(first, static_cast<std::size_t>(last - first));
  }
  void put(std::string_view text) { put(text.data(), text.size()); }
  [[gnu::noinline]] void grow(std::size_t n) {
    const auto used = static_cast<std::size_t>(p_ - out_.data());
    out_.resize(std::max(2 * out_.size(), used + n));
    p_ = out_.data() + used;
    end_ = out_.data() + out_.size();
  }

  static constexpr std::size_t kInitialRoom = 4096;  // a state record and then some
  std::string& out_;
  char* p_ = nullptr;  // the next byte to write
  char* end_ = nullptr;
  static constexpr int kMaxDepth = 16;  // our records nest four deep at most
  bool first_[kMaxDepth + 1] = {};
  int depth_ = 0;
  bool after_key_ = false;
};

}  // namespace huddle::sim::match
