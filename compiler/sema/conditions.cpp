#include "compiler/sema/conditions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>

namespace huddle::sema {
namespace {

using ir::Feature;
using ir::Op;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Atoms kept per predicate and per line: enough for any real condition; a generated monster is
// cut short, which only weakens the analysis (fewer atoms can only hide a contradiction).
constexpr std::size_t kMaxAtoms = 256;
// A whole-number range this narrow is searched value by value for `!=` holes.
constexpr double kMaxHoleSearch = 64;

// A quantity atoms bound: one number feature, or the difference a - b of two (a before b in
// the enumeration), which is how `ourActive < theirActive` and `goalDiff` compare.
struct Term {
  Feature a = Feature::Half;
  Feature b = Feature::Half;
  bool difference = false;
  bool operator==(const Term&) const = default;
};

enum class Relation : std::uint8_t { Lt, Le, Gt, Ge, Eq, Ne };

Relation negate(Relation r) {
  switch (r) {
    case Relation::Lt:
      return Relation::Ge;
    case Relation::Le:
      return Relation::Gt;
    case Relation::Gt:
      return Relation::Le;
    case Relation::Ge:
      return Relation::Lt;
    case Relation::Eq:
      return Relation::Ne;
    case Relation::Ne:
      return Relation::Eq;
  }
  return r;
}

// The relation with its sides swapped: a < b is b > a.
Relation mirror(Relation r) {
  switch (r) {
    case Relation::Lt:
      return Relation::Gt;
    case Relation::Le:
      return Relation::Ge;
    case Relation::Gt:
      return Relation::Lt;
    case Relation::Ge:
      return Relation::Le;
    default:
      return r;
  }
}

std::optional<Relation> relation_of(Op op) {
  switch (op) {
    case Op::Lt:
      return Relation::Lt;
    case Op::Le:
      return Relation::Le;
    case Op::Gt:
      return Relation::Gt;
    case Op::Ge:
      return Relation::Ge;
    case Op::Eq:
      return Relation::Eq;
    case Op::Ne:
      return Relation::Ne;
    default:
      return std::nullopt;
  }
}

bool whole_feature(Feature f) {
  switch (f) {
    case Feature::Half:
    case Feature::OurScore:
    case Feature::TheirScore:
    case Feature::GoalDiff:
    case Feature::OurActive:
    case Feature::TheirActive:
    case Feature::SelfNumber:
      return true;
    default:
      return false;
  }
}

bool whole_term(const Term& t) {
  return whole_feature(t.a) && (!t.difference || whole_feature(t.b));
}

enum class AtomKind : std::uint8_t {
  Compare,     // term relation value
  Possession,  // possession is one of `allowed`
  Truth,       // predicate's held value is `truth`
  Never,       // cannot hold (a literal `false`)
};

struct Atom {
  AtomKind kind = AtomKind::Never;
  Term term;
  Relation relation = Relation::Eq;
  double value = 0;
  std::uint8_t allowed = 0;  // bit v: PossessionValue v
  std::int32_t predicate = -1;
  bool truth = true;
  std::int32_t origin = -1;  // the predicate whose definition states the atom
};

// What a predicate guarantees when it holds and when it does not.
struct Summary {
  bool ready = false;   // computed (false for cycle members met before their turn)
  bool opaque = false;  // HOLD or a cycle: only its own Truth atom says anything
  std::vector<Atom> when_true;
  std::vector<Atom> when_false;
};

// A number operand as the analysis sees it: a constant, or ±term.
struct Linear {
  bool constant = false;
  double value = 0;
  Term term;
  double sign = 1;
};

class ConditionChecker {
 public:
  ConditionChecker(const SemanticModel& model, diag::Diagnostics& diagnostics)
      : model_(model), diagnostics_(diagnostics), summaries_(model.scope.predicates.size()) {}

  void run() {
    for (const std::int32_t predicate : model_.predicate_order) summarise(predicate);
    for (const ast::Play& play : model_.playbook->plays) {
      for (const ast::Applicable& line : play.applicable) check_line(line);
    }
  }

 private:
  const ExprInfo* info(const ast::Expr& e) const {
    const auto found = model_.exprs.find(&e);
    return found == model_.exprs.end() ? nullptr : &found->second;
  }

  static Term single(Feature f) {
    if (f == Feature::GoalDiff) return Term{Feature::OurScore, Feature::TheirScore, true};
    return Term{f, f, false};
  }

  // A feature, -feature, feature - feature or a constant; nullopt for anything else.
  std::optional<Linear> linear(const ast::Expr& e) const {
    const ExprInfo* x = info(e);
    if (x == nullptr || x->type != Type::Number) return std::nullopt;
    if (x->folded) return Linear{true, x->folded_value, {}, 1};
    if (x->op == Op::Feature) return Linear{false, 0, single(x->feature), 1};
    if (x->op == Op::Neg && e.args.size() == 1) {
      const ExprInfo* inner = info(e.args[0]);
      if (inner != nullptr && inner->op == Op::Feature && inner->type == Type::Number) {
        return Linear{false, 0, single(inner->feature), -1};
      }
      return std::nullopt;
    }
    if (x->op == Op::Sub && e.args.size() == 2) {
      const ExprInfo* left = info(e.args[0]);
      const ExprInfo* right = info(e.args[1]);
      const auto plain = [](const ExprInfo* side) {
        return side != nullptr && side->op == Op::Feature && side->type == Type::Number &&
               side->feature != Feature::GoalDiff;
      };
      if (!plain(left) || !plain(right) || left->feature == right->feature) return std::nullopt;
      return difference(left->feature, right->feature);
    }
    return std::nullopt;
  }

  // a - b, with the pair in enumeration order.
  static Linear difference(Feature a, Feature b) {
    if (a < b) return Linear{false, 0, Term{a, b, true}, 1};
    return Linear{false, 0, Term{b, a, true}, -1};
  }

  // comparison : additive compareOp additive — the atom it guarantees, if any.
  void comparison_atom(const ast::Expr& e, const ExprInfo& x, bool negated, double band,
                       std::int32_t origin, std::vector<Atom>& out) const {
    std::optional<Relation> relation = relation_of(x.op);
    if (!relation || e.args.size() != 2) return;
    Relation r = negated ? negate(*relation) : *relation;
    const ExprInfo* left = info(e.args[0]);
    const ExprInfo* right = info(e.args[1]);
    if (left == nullptr || right == nullptr) return;

    if (left->type == Type::Possession && right->type == Type::Possession) {
      const ExprInfo* constant = left->op == Op::Constant ? left : right;
      const ExprInfo* feature = left->op == Op::Constant ? right : left;
      if (constant->op != Op::Constant || feature->op != Op::Feature) return;
      if (r != Relation::Eq && r != Relation::Ne) return;
      const auto bit = static_cast<std::uint8_t>(1u << static_cast<unsigned>(constant->constant));
      Atom atom;
      atom.kind = AtomKind::Possession;
      atom.allowed = r == Relation::Eq ? bit : static_cast<std::uint8_t>(0x7 & ~bit);
      atom.origin = origin;
      out.push_back(atom);
      return;
    }

    std::optional<Linear> l = linear(e.args[0]);
    std::optional<Linear> rr = linear(e.args[1]);
    if (!l || !rr) return;
    Linear term;
    double value = 0;
    if (!l->constant && rr->constant) {
      term = *l;
      value = rr->value;
    } else if (l->constant && !rr->constant) {
      term = *rr;
      value = l->value;
      r = mirror(r);
    } else if (!l->constant && !rr->constant && !l->term.difference && !rr->term.difference &&
               l->sign == rr->sign && l->term.a != rr->term.a) {
      // a op b is a - b op 0; -a op -b is a - b mirrored op 0.
      term = difference(l->term.a, rr->term.a);
      if (l->sign < 0) r = mirror(r);
    } else {
      return;
    }
    if (!std::isfinite(value)) return;
    // A banded comparison's held result may lag by half the band either way.
    if (band > 0 && x.continuous != nullptr && r != Relation::Eq && r != Relation::Ne) {
      if (r == Relation::Lt || r == Relation::Le) {
        r = Relation::Le;
        value += band / 2;
      } else {
        r = Relation::Ge;
        value -= band / 2;
      }
    }
    if (term.sign < 0) {
      r = mirror(r);
      value = -value;
    }
    Atom atom;
    atom.kind = AtomKind::Compare;
    atom.term = term.term;
    atom.relation = r;
    atom.value = value;
    atom.origin = origin;
    out.push_back(atom);
  }

  // The atoms `root` guarantees when it is true (or, `negated`, false): a conjunction is
  // followed into its operands, a negated disjunction too (De Morgan); everything else that is
  // no atom is dropped, which only weakens the result.
  void collect(const ast::Expr& root, bool negated, double band, std::int32_t origin,
               std::vector<Atom>& out) const {
    std::vector<std::pair<const ast::Expr*, bool>> stack{{&root, negated}};
    while (!stack.empty() && out.size() < kMaxAtoms) {
      const auto [e, neg] = stack.back();
      stack.pop_back();
      const ExprInfo* x = info(*e);
      if (x == nullptr || x->type == Type::Error) continue;
      switch (x->op) {
        case Op::Constant:
          if (x->type == Type::Boolean && (x->constant != 0) == neg) {
            Atom never;
            never.kind = AtomKind::Never;
            never.origin = origin;
            out.push_back(never);
          }
          break;
        case Op::Not:
          if (e->args.size() == 1) stack.emplace_back(&e->args[0], !neg);
          break;
        case Op::And:
        case Op::Or:
          // Only `a and b` true, or `a or b` false, says something of both operands.
          if ((x->op == Op::And) != neg && e->args.size() == 2) {
            stack.emplace_back(&e->args[1], neg);
            stack.emplace_back(&e->args[0], neg);
          }
          break;
        case Op::Predicate:
          reference(x->predicate, !neg, origin, out);
          break;
        default:
          if (x->type == Type::Boolean) comparison_atom(*e, *x, neg, band, origin, out);
          break;
      }
    }
  }

  // A use of `predicate` that requires its value to be `truth`: that, and what it implies.
  void reference(std::int32_t predicate, bool truth, std::int32_t origin,
                 std::vector<Atom>& out) const {
    Atom atom;
    atom.kind = AtomKind::Truth;
    atom.predicate = predicate;
    atom.truth = truth;
    atom.origin = origin;
    out.push_back(atom);
    const Summary& summary = summaries_[static_cast<std::size_t>(predicate)];
    if (!summary.ready || summary.opaque) return;
    const std::vector<Atom>& implied = truth ? summary.when_true : summary.when_false;
    const std::size_t room = kMaxAtoms > out.size() ? kMaxAtoms - out.size() : 0;
    out.insert(out.end(), implied.begin(),
               implied.begin() + static_cast<std::ptrdiff_t>(std::min(room, implied.size())));
  }

  // predicateDecl : PREDICATE NAME ASSIGN expr predicateOption*  (what it guarantees)
  void summarise(std::int32_t predicate) {
    const auto slot = static_cast<std::size_t>(predicate);
    const PredicateInfo& p = model_.predicates[slot];
    Summary& summary = summaries_[slot];
    summary.opaque = p.in_cycle || p.hold > 0;
    if (!summary.opaque) {
      const ast::Expr& expr = model_.scope.predicates[slot]->expr;
      collect(expr, false, p.hysteresis, predicate, summary.when_true);
      collect(expr, true, p.hysteresis, predicate, summary.when_false);
    }
    summary.ready = true;
  }

  // --- one line ---------------------------------------------------------------------------

  struct LineAtom {
    Atom atom;
    std::size_t literal;
  };

  struct Bound {
    double value;
    bool strict;
    int source;  // index into the line's atoms; -1 for what the feature's nature gives
  };

  struct TermState {
    Term term;
    bool whole = false;
    Bound low{-kInfinity, false, -1};
    Bound high{kInfinity, false, -1};
    std::vector<std::pair<double, int>> holes;  // `!=` values and their atoms
  };

  void raise_low(TermState& t, double value, bool strict, int source) const {
    if (t.whole) {
      value = strict ? std::floor(value) + 1 : std::ceil(value);
      strict = false;
    }
    if (value > t.low.value || (value == t.low.value && strict && !t.low.strict)) {
      t.low = {value, strict, source};
    }
  }

  void lower_high(TermState& t, double value, bool strict, int source) const {
    if (t.whole) {
      value = strict ? std::ceil(value) - 1 : std::floor(value);
      strict = false;
    }
    if (value < t.high.value || (value == t.high.value && strict && !t.high.strict)) {
      t.high = {value, strict, source};
    }
  }

  // What every match guarantees about a feature: half is 1 or 2, counts and clocks are never
  // negative, our robots on the field are at most TEAM.
  TermState new_term(const Term& term) const {
    TermState t;
    t.term = term;
    t.whole = whole_term(term);
    if (term.difference) return t;
    switch (term.a) {
      case Feature::Half:
        raise_low(t, 1, false, -1);
        lower_high(t, 2, false, -1);
        break;
      case Feature::OurActive:
        raise_low(t, 0, false, -1);
        lower_high(t,
                   model_.settings.team_size_known ? model_.settings.team_size : ir::kMaxTeamSize,
                   false, -1);
        break;
      case Feature::TheirActive:
        raise_low(t, 0, false, -1);
        lower_high(t, ir::kMaxTeamSize, false, -1);
        break;
      case Feature::OurScore:
      case Feature::TheirScore:
      case Feature::TimeLeft:
      case Feature::HalfTimeLeft:
        raise_low(t, 0, false, -1);
        break;
      default:
        break;
    }
    return t;
  }

  // The atoms of the line that clash, or an empty list when the line can hold.
  std::vector<int> find_clash(const std::vector<LineAtom>& atoms) const {
    std::vector<TermState> terms;
    std::uint8_t possession_allowed = 0x7;
    std::array<int, 3> possession_removed_by{-1, -1, -1};
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      const Atom& atom = atoms[i].atom;
      const int index = static_cast<int>(i);
      switch (atom.kind) {
        case AtomKind::Never:
          return {index};
        case AtomKind::Truth:
          for (std::size_t j = 0; j < i; ++j) {
            const Atom& other = atoms[j].atom;
            if (other.kind == AtomKind::Truth && other.predicate == atom.predicate &&
                other.truth != atom.truth) {
              return {static_cast<int>(j), index};
            }
          }
          break;
        case AtomKind::Possession:
          for (unsigned v = 0; v < 3; ++v) {
            if ((possession_allowed & (1u << v)) != 0 && (atom.allowed & (1u << v)) == 0) {
              possession_removed_by[v] = index;
            }
          }
          possession_allowed &= atom.allowed;
          if (possession_allowed == 0) {
            return {possession_removed_by[0], possession_removed_by[1], possession_removed_by[2]};
          }
          break;
        case AtomKind::Compare: {
          auto found = std::find_if(terms.begin(), terms.end(),
                                    [&](const TermState& t) { return t.term == atom.term; });
          if (found == terms.end()) {
            terms.push_back(new_term(atom.term));
            found = terms.end() - 1;
          }
          TermState& t = *found;
          switch (atom.relation) {
            case Relation::Lt:
              lower_high(t, atom.value, true, index);
              break;
            case Relation::Le:
              lower_high(t, atom.value, false, index);
              break;
            case Relation::Gt:
              raise_low(t, atom.value, true, index);
              break;
            case Relation::Ge:
              raise_low(t, atom.value, false, index);
              break;
            case Relation::Eq:
              raise_low(t, atom.value, false, index);
              lower_high(t, atom.value, false, index);
              break;
            case Relation::Ne:
              t.holes.emplace_back(atom.value, index);
              break;
          }
          break;
        }
      }
    }
    for (const TermState& t : terms) {
      if (t.low.value > t.high.value ||
          (t.low.value == t.high.value && (t.low.strict || t.high.strict))) {
        return {t.low.source, t.high.source};
      }
      if (t.holes.empty()) continue;
      const auto hole_at = [&](double v) {
        return std::find_if(t.holes.begin(), t.holes.end(),
                            [&](const auto& hole) { return hole.first == v; });
      };
      std::vector<int> clash{t.low.source, t.high.source};
      if (t.low.value == t.high.value) {
        const auto hole = hole_at(t.low.value);
        if (hole == t.holes.end()) continue;
        clash.push_back(hole->second);
        return clash;
      }
      // Beyond 2^53 a double no longer holds every whole number, so `v + 1 == v` and a search
      // counted in doubles would never end: count the steps with an integer instead.
      constexpr double kExactWholeNumbers = 9007199254740992.0;  // 2^53
      if (!t.whole || !std::isfinite(t.low.value) || !std::isfinite(t.high.value) ||
          std::fabs(t.low.value) >= kExactWholeNumbers ||
          std::fabs(t.high.value) >= kExactWholeNumbers ||
          t.high.value - t.low.value > kMaxHoleSearch) {
        continue;
      }
      bool every_value_excluded = true;
      const auto steps = static_cast<std::int64_t>(t.high.value - t.low.value);
      for (std::int64_t step = 0; step <= steps && every_value_excluded; ++step) {
        const double v = t.low.value + static_cast<double>(step);
        const auto hole = hole_at(v);
        if (hole == t.holes.end()) {
          every_value_excluded = false;
        } else {
          clash.push_back(hole->second);
        }
      }
      if (every_value_excluded) return clash;
    }
    return {};
  }

  // playDirective : APPLICABLE literal+
  void check_line(const ast::Applicable& line) {
    std::vector<LineAtom> atoms;
    for (std::size_t i = 0; i < line.literals.size(); ++i) {
      const ast::Literal& literal = line.literals[i];
      const std::int32_t predicate = model_.scope.find_predicate(literal.predicate.text);
      if (predicate < 0) return;  // reported as PB201
      std::vector<Atom> implied;
      reference(predicate, !literal.negated, predicate, implied);
      for (const Atom& atom : implied) {
        if (atoms.size() >= kMaxAtoms) break;
        atoms.push_back({atom, i});
      }
    }
    std::vector<int> clash = find_clash(atoms);
    clash.erase(std::remove(clash.begin(), clash.end(), -1), clash.end());
    if (clash.empty()) return;
    report(line, atoms, clash);
  }

  void report(const ast::Applicable& line, const std::vector<LineAtom>& atoms,
              std::vector<int> clash) {
    std::sort(clash.begin(), clash.end(), [&](int a, int b) {
      const std::size_t la = atoms[static_cast<std::size_t>(a)].literal;
      const std::size_t lb = atoms[static_cast<std::size_t>(b)].literal;
      return la != lb ? la < lb : a < b;
    });
    std::vector<std::size_t> literals;
    std::vector<std::int32_t> predicates;
    const auto note_predicate = [&](std::int32_t p) {
      if (p >= 0 && std::find(predicates.begin(), predicates.end(), p) == predicates.end()) {
        predicates.push_back(p);
      }
    };
    for (const int index : clash) {
      const LineAtom& atom = atoms[static_cast<std::size_t>(index)];
      if (std::find(literals.begin(), literals.end(), atom.literal) == literals.end()) {
        literals.push_back(atom.literal);
      }
      note_predicate(model_.scope.find_predicate(line.literals[atom.literal].predicate.text));
      note_predicate(atom.atom.origin);
    }

    std::string names;
    for (std::size_t i = 0; i < literals.size(); ++i) {
      if (i > 0) names += i + 1 == literals.size() ? " and " : ", ";
      const ast::Literal& literal = line.literals[literals[i]];
      names += literal.negated ? "`!" : "`";
      names += literal.predicate.text;
      names += '`';
    }
    names += literals.size() == 1 ? " can never hold" : " exclude each other";

    diag::Diagnostic& d =
        diagnostics_.report(diag::DiagKind::ContradictoryConjunction, line.range, {names});
    for (const std::int32_t p : predicates) {
      const ast::Name& name = model_.scope.predicates[static_cast<std::size_t>(p)]->name;
      diag::Diagnostics::add_note(d, diag::DiagKind::ConflictingCondition, name.range, {name.text});
    }
  }

  const SemanticModel& model_;
  diag::Diagnostics& diagnostics_;
  std::vector<Summary> summaries_;
};

}  // namespace

void check_conditions(const SemanticModel& model, diag::Diagnostics& diagnostics) {
  ConditionChecker(model, diagnostics).run();
}

}  // namespace huddle::sema
