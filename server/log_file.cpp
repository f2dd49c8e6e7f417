#include "server/log_file.h"

namespace huddle::server {

LogFile::LogFile(std::string path) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "wb");
}

LogFile::~LogFile() { close(); }

void LogFile::write_line(std::string_view line) {
  if (file_ == nullptr || failed_) return;
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
      std::fputc('\n', file_) == EOF) {
    failed_ = true;
  }
}

void LogFile::flush() {
  if (file_ != nullptr && std::fflush(file_) != 0) failed_ = true;
}

void LogFile::close() {
  if (file_ == nullptr) return;
  if (std::fclose(file_) != 0) failed_ = true;
  file_ = nullptr;
}

}  // namespace huddle::server
