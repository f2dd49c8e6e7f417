// Walking an expression without recursion. The parser bounds a chain of operators and the
// nesting of parentheses separately, so a tree can still be thousands of nodes deep; every
// phase after it walks with an explicit stack so that no input can exhaust the real one.
#pragma once

#include <cstddef>
#include <vector>

#include "compiler/syntax/ast.h"

namespace huddle::sema {

// Calls visit(node) for every node of `root`, each after all of its operands (left to right):
// the order in which a tape evaluates them.
template <class Visit>
void for_each_postorder(const ast::Expr& root, Visit&& visit) {
  struct Frame {
    const ast::Expr* node;
    std::size_t next_child;
  };
  std::vector<Frame> stack;
  stack.push_back({&root, 0});
  while (!stack.empty()) {
    Frame& top = stack.back();
    if (top.next_child < top.node->args.size()) {
      const ast::Expr* child = &top.node->args[top.next_child++];
      stack.push_back({child, 0});  // invalidates `top`, which is not used again
      continue;
    }
    const ast::Expr* node = top.node;
    stack.pop_back();
    visit(*node);
  }
}

}  // namespace huddle::sema
