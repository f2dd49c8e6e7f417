// Validation of an in-memory IR: every index in range, every tape well formed and well typed,
// every count consistent with the team. A playbook that passes can be run by the evaluator
// (ir/eval.h) and the simulator with no further checks. The loader (ir_loader.h) runs
// this after reading JSON; the compiler's tests run it on what lowering produces. docs/ir.md
// lists every rule.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "ir/ir.h"

namespace huddle::ir {

// One problem with an IR: where it is, as a JSON pointer into the IR's JSON form
// ("/plays/2/roles_for_count/1/0"; empty for the document as a whole), and what is wrong.
struct IrError {
  std::string pointer;
  std::string message;

  // "/plays/2/roles_for_count/1/0: role index 17 out of range (12 roles)"; just the message when
  // the pointer is empty.
  std::string to_string() const;
};

// Reports stop after this many errors (the last entry then says so): a broken generator can get
// every node of a huge file wrong, and nobody reads the ten-thousandth error.
inline constexpr std::size_t kMaxIrErrors = 100;

// Appends an error unless `errors` already holds kMaxIrErrors; the one after those says that the
// report stops there. Every producer of IrErrors (the JSON reader, validate) appends through it.
void add_ir_error(std::vector<IrError>& errors, std::string pointer, std::string message);

// Every rule docs/ir.md states, in document order; empty when the playbook is valid.
std::vector<IrError> validate(const Playbook& playbook);

// Escapes one reference token of a JSON pointer (RFC 6901): `~` as `~0`, `/` as `~1`.
std::string escape_pointer_token(std::string_view token);

}  // namespace huddle::ir
