// Lowering: a checked SemanticModel and the ASTs it points into -> the IR (ir/ir.h),
// exactly as its comments document it. Deterministic: the same input gives the same IR.
#pragma once

#include <string_view>

#include "compiler/sema/semantic_model.h"
#include "ir/ir.h"

namespace huddle::lower {

// Only for a model whose analysis reported no error (every name resolved, every count right).
// `source_path` is the playbook's path as given; the IR keeps its file name without folders.
ir::Playbook lower(const sema::SemanticModel& model, std::string_view source_path);

// The file name of `path` without its folders ("plays/a.play" -> "a.play").
std::string_view file_name(std::string_view path);

}  // namespace huddle::lower
