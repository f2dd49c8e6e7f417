#include "compiler/sema/references.h"

#include <algorithm>
#include <tuple>

#include "ir/names.h"

namespace huddle::sema {
namespace {

class Collector {
 public:
  explicit Collector(const SemanticModel& model) : model_(model) {}

  void add(SymbolKind kind, std::int32_t index, const diag::SourceRange& range) {
    if (index >= 0 && range.valid()) out_.push_back(Reference{kind, index, range});
  }
  void predicate(const ast::Name& name) {
    add(SymbolKind::Predicate, model_.scope.find_predicate(name.text), name.range);
  }
  void role(const ast::Name& name) {
    add(SymbolKind::Role, model_.scope.find_role(name.text), name.range);
  }
  void play(const ast::Name& name) {
    add(SymbolKind::Play, model_.scope.find_play(name.text), name.range);
  }

  // roleClause : BEHAVIOR NAME, in either file.
  void behaviors(const ast::Playbook& file) {
    for (const ast::Role& role : file.roles) {
      for (const ast::Name& behavior : role.behaviors) {
        if (const auto found = ir::find_behavior(behavior.text)) {
          add(SymbolKind::Behavior, static_cast<std::int32_t>(*found), behavior.range);
        }
      }
    }
  }

  // The playbook's plays and settings (the prelude has neither).
  void playbook(const ast::Playbook& file) {
    for (const ast::Play& play : file.plays) {
      for (const ast::Applicable& line : play.applicable) {
        for (const ast::Literal& literal : line.literals) predicate(literal.predicate);
      }
      for (const ast::RolesDirective& roles : play.roles) {
        for (const ast::Name& name : roles.roles) role(name);
      }
      for (const ast::OrderDirective& order : play.orders) {
        for (const ast::Name& name : order.roles) role(name);
      }
    }
    for (const ast::DefaultSetting& setting : file.defaults) play(setting.play);
    for (const ast::Forbid& forbid : file.forbids) {
      play(forbid.from);
      play(forbid.to);
    }
    for (const ast::Fixed& fixed : file.fixeds) role(fixed.role);
    // An OUTCOME names a predicate unless the word is a built-in outcome's.
    for (const ast::OutcomeLine& line : file.outcomes) {
      if (ir::find_outcome_word(line.outcome.text) == nullptr) predicate(line.outcome);
    }
  }

  // The expression nodes the type checker resolved to a predicate or a feature.
  void expressions() {
    for (const auto& [expr, info] : model_.exprs) {
      if (info.type == Type::Error) continue;
      if (info.op == ir::Op::Predicate) {
        add(SymbolKind::Predicate, info.predicate, expr->name_range);
      } else if (info.op == ir::Op::Feature) {
        const bool member = expr->kind == ast::Expr::Kind::Member;
        add(SymbolKind::Feature, static_cast<std::int32_t>(info.feature),
            member ? expr->range : expr->name_range);
      }
    }
  }

  std::vector<Reference> take() {
    // model_.exprs is a hash map: sort so that the list is the same on every run.
    std::sort(out_.begin(), out_.end(), [](const Reference& a, const Reference& b) {
      return std::tie(a.range.file, a.range.line, a.range.column) <
             std::tie(b.range.file, b.range.line, b.range.column);
    });
    return std::move(out_);
  }

 private:
  const SemanticModel& model_;
  std::vector<Reference> out_;
};

}  // namespace

std::vector<Reference> collect_references(const SemanticModel& model) {
  Collector collector(model);
  collector.behaviors(*model.prelude);
  if (model.playbook != model.prelude) collector.behaviors(*model.playbook);
  collector.playbook(*model.playbook);
  collector.expressions();
  return collector.take();
}

}  // namespace huddle::sema
