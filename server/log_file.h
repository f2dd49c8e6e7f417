// A match log on disk: the LogSink the server's match writes through. Lines are buffered and
// flushed about once a second by the runner (so GET /api/logs/<name> shows a live match) and on
// close; a write failure is remembered, never thrown across the match.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

#include "sim/match/match_log.h"

namespace huddle::server {

class LogFile final : public sim::match::LogSink {
 public:
  // Opens `path` for writing (truncating it); check ok().
  explicit LogFile(std::string path);
  ~LogFile() override;
  LogFile(const LogFile&) = delete;
  LogFile& operator=(const LogFile&) = delete;

  void write_line(std::string_view line) override;
  void flush();
  void close();

  bool ok() const { return file_ != nullptr && !failed_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

}  // namespace huddle::server
