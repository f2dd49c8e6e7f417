#include "compiler/sema/warnings.h"

#include <algorithm>
#include <cstddef>
#include <string>

#include "compiler/sema/conditions.h"
#include "compiler/sema/postorder.h"
#include "ir/names.h"

namespace huddle::sema {
namespace {

using diag::DiagKind;
using ir::Op;

bool is_ordering(Op op) { return op == Op::Lt || op == Op::Le || op == Op::Gt || op == Op::Ge; }
bool is_comparison(Op op) { return is_ordering(op) || op == Op::Eq || op == Op::Ne; }

// predicateDecl : PREDICATE NAME ASSIGN expr predicateOption*  (PB503, PB505)
void check_stability(const SemanticModel& model, std::size_t slot, diag::Diagnostics& diagnostics) {
  const ast::Predicate& predicate = *model.scope.predicates[slot];
  const PredicateInfo& info = model.predicates[slot];
  const bool damped = info.has_hysteresis || info.has_hold;
  bool banded = false;  // some comparison the HYSTERESIS applies to
  bool has_error = false;
  for_each_postorder(predicate.expr, [&](const ast::Expr& e) {
    const auto found = model.exprs.find(&e);
    if (found == model.exprs.end() || found->second.type == Type::Error) {
      has_error = true;
      return;
    }
    const ExprInfo& x = found->second;
    if (!is_comparison(x.op) || x.continuous == nullptr) return;
    banded |= is_ordering(x.op);
    if (!damped) {
      diagnostics.report(DiagKind::UnstableComparison, e.range, {std::string(x.continuous->name)});
    }
  });
  if (info.has_hysteresis && !banded && !has_error) {
    diagnostics.report(DiagKind::HysteresisUnused, predicate.hysteresis_range,
                       {predicate.name.text});
  }
}

// playDirective : WEIGHT signedNumber  (PB501, against the default play's). Only Fig. 3's
// ladder: a weighted draw picks lighter plays too, and ADAPT moves the weights.
void check_selectable(const SemanticModel& model, diag::Diagnostics& diagnostics) {
  const std::int32_t default_index = model.settings.default_play;
  if (default_index < 0) return;
  if (model.settings.selection == ir::Selection::Weighted || model.settings.adapt != nullptr) {
    return;
  }
  const auto weight_text = [](const ast::Play& play) {
    return play.weights.empty() ? std::string("1") : play.weights.front().weight.text;
  };
  const ast::Play& default_play = *model.scope.plays[static_cast<std::size_t>(default_index)];
  const double default_weight = model.plays[static_cast<std::size_t>(default_index)].weight;
  const std::string default_text = weight_text(default_play);
  for (std::size_t i = 0; i < model.scope.plays.size(); ++i) {
    if (static_cast<std::int32_t>(i) == default_index) continue;
    if (model.plays[i].weight > default_weight) continue;
    const ast::Play& play = *model.scope.plays[i];
    diag::Diagnostic& d = diagnostics.report(
        DiagKind::UnselectablePlay, play.name.range,
        {play.name.text, weight_text(play), default_text, default_play.name.text});
    diag::Diagnostics::add_note(d, DiagKind::DefaultPlayHere, default_play.name.range,
                                {default_play.name.text});
  }
}

// forbidDecl : FORBID NAME ARROW NAME  (PB504: all of them together)
void check_way_out(const SemanticModel& model, diag::Diagnostics& diagnostics) {
  const std::size_t plays = model.scope.plays.size();
  if (plays < 2) return;
  std::vector<ir::Forbid> forbids = model.settings.forbids;
  const auto key = [](const ir::Forbid& f) { return std::pair(f.from, f.to); };
  std::sort(forbids.begin(), forbids.end(),
            [&](const ir::Forbid& a, const ir::Forbid& b) { return key(a) < key(b); });
  forbids.erase(
      std::unique(forbids.begin(), forbids.end(),
                  [&](const ir::Forbid& a, const ir::Forbid& b) { return key(a) == key(b); }),
      forbids.end());
  // Sorted, distinct and never from a play to itself: a run of plays - 1 pairs from one play
  // forbids it every other play.
  for (std::size_t begin = 0; begin < forbids.size();) {
    std::size_t end = begin;
    while (end < forbids.size() && forbids[end].from == forbids[begin].from) ++end;
    if (end - begin == plays - 1) {
      const ast::Play& play = *model.scope.plays[static_cast<std::size_t>(forbids[begin].from)];
      diagnostics.report(DiagKind::ForbidNoWayOut, play.name.range, {play.name.text});
    }
    begin = end;
  }
}

// playDirective : WEIGHT signedNumber under SELECTION weighted  (PB510)
void check_drawable(const SemanticModel& model, diag::Diagnostics& diagnostics) {
  // Under ADAPT such a weight is outside its BOUNDS, an error already (PB316).
  if (model.settings.selection != ir::Selection::Weighted || model.settings.adapt != nullptr) {
    return;
  }
  for (std::size_t i = 0; i < model.scope.plays.size(); ++i) {
    // The default play still runs when nothing else can be drawn, and in fallback.
    if (static_cast<std::int32_t>(i) == model.settings.default_play) continue;
    if (model.plays[i].weight > 0) continue;
    const ast::Play& play = *model.scope.plays[i];
    diagnostics.report(DiagKind::NeverDrawn, play.weights.front().range,
                       {play.name.text, play.weights.front().weight.text});
  }
}

// outcomeDecl : OUTCOME NAME signedNumber  (PB508, PB509)
void check_outcomes_used(const SemanticModel& model, diag::Diagnostics& diagnostics) {
  const std::vector<ast::OutcomeLine>& lines = model.playbook->outcomes;
  if (lines.empty()) return;
  const Settings& settings = model.settings;
  if (settings.adapt == nullptr && settings.selection != ir::Selection::Weighted) {
    diagnostics.report(DiagKind::OutcomesUnused, lines.front().range);
  }
  const bool any_duration =
      std::any_of(model.scope.plays.begin(), model.scope.plays.end(),
                  [](const ast::Play* play) { return !play->durations.empty(); });
  if (any_duration) return;
  for (const ast::OutcomeLine& line : lines) {
    const ir::OutcomeInfo* builtin = ir::find_outcome_word(line.outcome.text);
    if (builtin != nullptr && builtin->kind == ir::OutcomeKind::Timeout) {
      diagnostics.report(DiagKind::TimeoutNeverHappens, line.range);
      return;  // the same line twice is PB218 already
    }
  }
}

}  // namespace

void report_warnings(const SemanticModel& model, diag::Diagnostics& diagnostics) {
  for (std::size_t slot = 0; slot < model.scope.predicates.size(); ++slot) {
    check_stability(model, slot, diagnostics);
  }
  check_selectable(model, diagnostics);
  check_drawable(model, diagnostics);
  check_outcomes_used(model, diagnostics);
  check_conditions(model, diagnostics);
  check_way_out(model, diagnostics);
}

}  // namespace huddle::sema
