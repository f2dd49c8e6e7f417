#include "cli/install_paths.h"

#include <system_error>

namespace huddle::cli {
namespace fs = std::filesystem;

namespace {

// A folder is huddle's data folder when it holds the viewer's page: a stray share/huddle left
// by something else is not taken for it.
bool holds_data(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "web" / "index.html", ec);
}

}  // namespace

std::vector<fs::path> data_dir_candidates() {
  std::vector<fs::path> candidates;
  std::error_code ec;
  // Linux's link to the running executable: PREFIX/bin/huddle gives PREFIX/share/huddle.
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return candidates;
  candidates.push_back(self.parent_path().parent_path() / "share" / "huddle");
  // The executable where the build put it: the sources it was built from. A copy elsewhere
  // (installed, or moved) never reads a source tree that happens to be on the machine.
  if (fs::equivalent(self.parent_path(), HUDDLE_BINARY_DIR, ec)) {
    candidates.emplace_back(HUDDLE_SOURCE_DIR);
  }
  return candidates;
}

std::optional<fs::path> data_dir() {
  for (const fs::path& dir : data_dir_candidates()) {
    if (holds_data(dir)) return dir;
  }
  return std::nullopt;
}

std::string example_playbook(const std::string& file_name) {
  const std::optional<fs::path> dir = data_dir();
  return dir ? (*dir / "plays" / file_name).string() : std::string();
}

std::string where_data_was_looked_for() {
  std::string text = "looked for web/index.html in ";
  const std::vector<fs::path> candidates = data_dir_candidates();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (i > 0) text += i + 1 == candidates.size() ? " and " : ", ";
    text += candidates[i].string();
  }
  return text;
}

}  // namespace huddle::cli
