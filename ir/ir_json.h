// The IR's JSON form (docs/ir.md): what `huddle compile` prints and the simulator loads.
// nlohmann-json stays inside ir_json.cpp; this header is plain.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ir/ir.h"
#include "ir/validate.h"

namespace huddle::ir {

// Pretty JSON, two-space indent, trailing newline; keys in a fixed order (ir_version first),
// enumerations by name, numbers that read back as the same doubles, expression nodes without the
// fields their op does not use. Byte-identical for equal playbooks. A container holding only
// numbers, strings and booleans is written on one line. Never throws: a value outside its
// enumeration is written as "?" (which the loader rejects); validate() first to be sure.
std::string to_json_text(const Playbook& playbook);

// Reads the JSON form: syntax, the keys of every object, the JSON type of every value, the
// names of enumerations, and ir_version (a different version stops the reading there). It does
// not check indices, counts or tape types: that is validate()'s work, and load_ir (ir_loader.h)
// does both. Appends to `errors` and returns nullopt on any error; never throws.
std::optional<Playbook> from_json_text(std::string_view text, std::vector<IrError>& errors);

}  // namespace huddle::ir
