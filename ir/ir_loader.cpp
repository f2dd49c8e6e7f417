#include "ir/ir_loader.h"

#include <cerrno>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>

#include "ir/ir_json.h"

namespace huddle::ir {

LoadResult load_ir(std::string_view json_text) {
  LoadResult result;
  try {
    std::optional<Playbook> playbook = from_json_text(json_text, result.errors);
    if (!playbook) return result;
    result.errors = validate(*playbook);
    if (result.errors.empty()) result.playbook = std::move(playbook);
  } catch (const std::exception& error) {  // only std::bad_alloc can get here
    result.playbook.reset();
    add_ir_error(result.errors, "", std::string("could not load the IR: ") + error.what());
  }
  return result;
}

LoadResult load_ir_file(const std::filesystem::path& path) {
  LoadResult result;
  const std::string shown = "`" + path.string() + "`";
  try {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      add_ir_error(result.errors, "", shown + " is a folder, not an IR file");
      return result;
    }
    std::ifstream file(path, std::ios::binary);
    if (!file) {
      add_ir_error(result.errors, "", "cannot open " + shown + ": " + std::strerror(errno));
      return result;
    }
    std::string text;
    char buffer[1 << 16];
    while (file.read(buffer, sizeof buffer) || file.gcount() > 0) {
      if (text.size() + static_cast<std::size_t>(file.gcount()) > kMaxIrFileBytes) {
        add_ir_error(result.errors, "",
                     shown + " is larger than " + std::to_string(kMaxIrFileBytes >> 20) +
                         " MiB, too large for an IR");
        return result;
      }
      text.append(buffer, static_cast<std::size_t>(file.gcount()));
    }
    if (file.bad()) {
      add_ir_error(result.errors, "", "cannot read " + shown);
      return result;
    }
    return load_ir(text);
  } catch (const std::exception& error) {
    result.errors.clear();
    add_ir_error(result.errors, "", "cannot read " + shown + ": " + error.what());
    return result;
  }
}

}  // namespace huddle::ir
