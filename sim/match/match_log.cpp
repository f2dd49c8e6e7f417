#include "sim/match/match_log.h"

#include <cstdio>

namespace huddle::sim::match {

const LogValue* LogEvent::find(std::string_view key) const {
  for (const LogField& field : fields) {
    if (field.key == key) return &field.value;
  }
  return nullptr;
}

std::int64_t LogEvent::integer(std::string_view key, std::int64_t otherwise) const {
  const LogValue* value = find(key);
  if (value == nullptr) return otherwise;
  if (const auto* i = std::get_if<std::int64_t>(value)) return *i;
  return otherwise;
}

double LogEvent::number(std::string_view key, double otherwise) const {
  const LogValue* value = find(key);
  if (value == nullptr) return otherwise;
  if (const auto* d = std::get_if<double>(value)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(value)) return static_cast<double>(*i);
  return otherwise;
}

std::string_view LogEvent::text(std::string_view key) const {
  const LogValue* value = find(key);
  if (value == nullptr) return {};
  if (const auto* s = std::get_if<std::string>(value)) return *s;
  return {};
}

bool LogEvent::flag(std::string_view key) const {
  const LogValue* value = find(key);
  if (value == nullptr) return false;
  if (const auto* b = std::get_if<bool>(value)) return *b;
  return false;
}

std::string fnv1a64_hex(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;
  }
  char digits[17];
  std::snprintf(digits, sizeof digits, "%016llx", static_cast<unsigned long long>(hash));
  return digits;
}

}  // namespace huddle::sim::match
