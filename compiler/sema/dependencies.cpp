#include "compiler/sema/dependencies.h"

#include <algorithm>
#include <cstddef>
#include <tuple>

namespace huddle::sema {
namespace {

// Where a predicate is declared, for "the member declared first": the playbook's file before
// the prelude's, then by position.
std::tuple<bool, std::uint32_t, std::uint32_t> position_key(const SemanticModel& model,
                                                            std::int32_t predicate) {
  const ast::Name& name = model.scope.predicates[static_cast<std::size_t>(predicate)]->name;
  const bool in_prelude = name.range.file != model.playbook->file;
  return {in_prelude, name.range.line, name.range.column};
}

}  // namespace

// Tarjan's strongly connected components, with an explicit stack. Components come out with
// every component they depend on before them, which is the evaluation order; a component of
// more than one predicate, or of one that reads itself, is a cycle.
void order_predicates(SemanticModel& model, diag::Diagnostics& diagnostics) {
  const std::size_t count = model.scope.predicates.size();
  constexpr std::int32_t kUnvisited = -1;
  std::vector<std::int32_t> index(count, kUnvisited);
  std::vector<std::int32_t> low(count, 0);
  std::vector<bool> on_stack(count, false);
  std::vector<std::int32_t> component_stack;
  struct Frame {
    std::int32_t predicate;
    std::size_t next_edge;
  };
  std::vector<Frame> frames;
  std::int32_t counter = 0;
  model.predicate_order.clear();
  model.predicate_order.reserve(count);

  const auto enter = [&](std::int32_t v) {
    index[static_cast<std::size_t>(v)] = low[static_cast<std::size_t>(v)] = counter++;
    component_stack.push_back(v);
    on_stack[static_cast<std::size_t>(v)] = true;
    frames.push_back({v, 0});
  };

  for (std::size_t root = 0; root < count; ++root) {
    if (index[root] != kUnvisited) continue;
    enter(static_cast<std::int32_t>(root));
    while (!frames.empty()) {
      Frame& frame = frames.back();
      const auto v = static_cast<std::size_t>(frame.predicate);
      const std::vector<std::int32_t>& edges = model.predicates[v].depends_on;
      if (frame.next_edge < edges.size()) {
        const std::int32_t w = edges[frame.next_edge++];
        const auto wi = static_cast<std::size_t>(w);
        if (index[wi] == kUnvisited) {
          enter(w);  // invalidates `frame`
        } else if (on_stack[wi]) {
          low[v] = std::min(low[v], index[wi]);
        }
        continue;
      }
      if (low[v] == index[v]) {
        const std::size_t first = model.predicate_order.size();
        std::int32_t w = 0;
        do {
          w = component_stack.back();
          component_stack.pop_back();
          on_stack[static_cast<std::size_t>(w)] = false;
          model.predicate_order.push_back(w);
        } while (w != frame.predicate);
        const auto begin = model.predicate_order.begin() + static_cast<std::ptrdiff_t>(first);
        std::sort(begin, model.predicate_order.end());
        const bool reads_itself =
            std::find(edges.begin(), edges.end(), frame.predicate) != edges.end();
        if (model.predicate_order.size() - first > 1 || reads_itself) {
          std::int32_t reported = *begin;
          for (auto it = begin; it != model.predicate_order.end(); ++it) {
            model.predicates[static_cast<std::size_t>(*it)].in_cycle = true;
            if (position_key(model, *it) < position_key(model, reported)) reported = *it;
          }
          const ast::Name& name = model.scope.predicates[static_cast<std::size_t>(reported)]->name;
          diagnostics.report(diag::DiagKind::PredicateCycle, name.range, {name.text});
        }
      }
      frames.pop_back();
      if (!frames.empty()) {
        const auto u = static_cast<std::size_t>(frames.back().predicate);
        low[u] = std::min(low[u], low[v]);
      }
    }
  }
}

}  // namespace huddle::sema
