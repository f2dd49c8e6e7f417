// Loading an IR for the simulator: the JSON form read, every rule of docs/ir.md checked. A
// playbook that loads can be run by the evaluator (eval.h) with no further checks, and writing it
// back with to_json_text gives the canonical form of the text it came from.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "ir/ir.h"
#include "ir/validate.h"

namespace huddle::ir {

struct LoadResult {
  std::optional<Playbook> playbook;  // set exactly when `errors` is empty
  std::vector<IrError> errors;  // each with the JSON pointer of its place; kMaxIrErrors at most

  bool ok() const { return playbook.has_value(); }
};

// The largest IR file load_ir_file reads: a real playbook's IR is some hundred kilobytes, and a
// simulator should not be made to swallow an arbitrary file whole.
inline constexpr std::size_t kMaxIrFileBytes = std::size_t{64} << 20;

// Reads and validates. Never throws and never crashes, whatever the text.
LoadResult load_ir(std::string_view json_text);

// The same for a file; a file that cannot be read, or is larger than kMaxIrFileBytes, gives one
// error naming the file.
LoadResult load_ir_file(const std::filesystem::path& path);

}  // namespace huddle::ir
