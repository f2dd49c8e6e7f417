// The prelude: the standard predicates and roles of both papers, written in the playbook
// language itself (compiler/prelude/prelude.play) and visible to every playbook.
#pragma once

#include <string_view>

namespace huddle::compiler {

// The exact text of compiler/prelude/prelude.play, embedded at build time.
std::string_view prelude_text();

// The path diagnostics use for the prelude.
inline constexpr std::string_view kPreludePath = "<prelude>";

}  // namespace huddle::compiler
