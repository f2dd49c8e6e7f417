// Hand-built IRs for the IR tests: a tape builder, and a small playbook that uses every op,
// feature, behavior and role form (the compiler is not needed to test the IR's own library).
#pragma once

#include <cstdint>
#include <string>

#include "ir/ir.h"

namespace huddle::ir::testing {

// Appends nodes to an expression and returns their indices; each node's type follows its op.
class Tape {
 public:
  std::int32_t number(double value);
  std::int32_t boolean(bool value);
  std::int32_t possession(PossessionValue value);
  std::int32_t feature(Feature feature);
  std::int32_t predicate(std::int32_t index);
  std::int32_t op(Op op, std::int32_t a, std::int32_t b = -1, std::int32_t c = -1);
  // Lt, Le, Gt, Ge; a band > 0 takes the next state slot.
  std::int32_t compare(Op op, std::int32_t a, std::int32_t b, double band = 0);

  // The expression, its type that of the last node.
  Expr done() const;

 private:
  std::int32_t push(Node node);
  Expr expr_;
};

// A four-robot playbook with one FIXED robot: eight predicates, nine roles (one per behavior),
// three plays (ROLES and ORDER forms, with and without APPLICABLE), one FORBID.
Playbook sample_playbook(Scheme scheme = Scheme::PlayBased);

// The text of a file of the repository (tests run from the repository root).
std::string read_source_file(const std::string& relative_path);

}  // namespace huddle::ir::testing
