#include "compiler/sema/checks.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <unordered_map>

#include "compiler/sema/types.h"
#include "ir/names.h"

namespace huddle::sema {
namespace {

using diag::DiagKind;

// A literal the parser could read. One out of range is reported there and read as 0; it must
// not be reported again as a bad value.
bool readable(const ast::Number& n) {
  if (!std::isfinite(n.value)) return false;
  return n.value != 0 || n.text.find_first_of("123456789") == std::string::npos;
}

bool is_whole(double value) { return std::floor(value) == value; }

// A readable whole number, or PB106. Range checks follow on the double, before any conversion
// to int, so that a huge count cannot overflow.
bool expect_whole(const ast::Number& n, diag::Diagnostics& diagnostics) {
  if (!readable(n)) return false;
  if (is_whole(n.value)) return true;
  diagnostics.report(DiagKind::ExpectedWholeNumber, n.range, {n.text});
  return false;
}

void report_repeat(diag::Diagnostics& diagnostics, DiagKind kind, diag::SourceRange second,
                   diag::SourceRange first, std::initializer_list<std::string> args) {
  diag::Diagnostic& d = diagnostics.report(kind, second, args);
  diag::Diagnostics::add_note(d, DiagKind::FirstGivenHere, first);
}

// A setting given more than once: the first counts, every later one is PB208.
template <class Setting>
const Setting* first_setting(const std::vector<Setting>& settings, std::string_view keyword,
                             diag::Diagnostics& diagnostics) {
  if (settings.empty()) return nullptr;
  for (std::size_t i = 1; i < settings.size(); ++i) {
    report_repeat(diagnostics, DiagKind::DuplicateSetting, settings[i].range, settings[0].range,
                  {std::string(keyword)});
  }
  return &settings[0];
}

// "`a`, `b`, `c`": the names of a table, for "expected one of …".
template <class Table>
std::string quoted_names(const Table& table) {
  std::string out;
  for (const auto& entry : table) {
    if (!out.empty()) out += ", ";
    out += '`';
    out += entry.name;
    out += '`';
  }
  return out;
}

// The prelude declaration that goes by `name` in another namespace, if any: a coach who writes
// `ROLES 1 fewerPlayers` or `DEFAULT Goalkeeper` meant something the prelude has, as another
// kind of thing, and the note shows which.
const ast::Name* prelude_namesake(const SemanticModel& model, std::string_view name) {
  const auto in_prelude = [&](const ast::Name& declared) {
    return declared.range.file == model.prelude->file && model.prelude != model.playbook;
  };
  if (const std::int32_t p = model.scope.find_predicate(name); p >= 0) {
    const ast::Name& declared = model.scope.predicates[static_cast<std::size_t>(p)]->name;
    if (in_prelude(declared)) return &declared;
  }
  if (const std::int32_t r = model.scope.find_role(name); r >= 0) {
    const ast::Name& declared = model.scope.roles[static_cast<std::size_t>(r)]->name;
    if (in_prelude(declared)) return &declared;
  }
  return nullptr;
}

// PB201, PB202 or PB204 for `name`, with a PB903 note at a namesake in the prelude.
void report_unknown(const SemanticModel& model, DiagKind kind, const ast::Name& name,
                    diag::Diagnostics& diagnostics) {
  diag::Diagnostic& d = diagnostics.report(kind, name.range, {name.text});
  if (const ast::Name* namesake = prelude_namesake(model, name.text)) {
    diag::Diagnostics::add_note(d, DiagKind::DeclaredInPrelude, namesake->range, {name.text});
  }
}

// teamDecl : TEAM NUMBER
void check_team(SemanticModel& model, diag::Diagnostics& diagnostics) {
  Settings& settings = model.settings;
  const ast::TeamSetting* team = first_setting(model.playbook->teams, "TEAM", diagnostics);
  if (team == nullptr) return;
  settings.team_size_known = false;
  if (!expect_whole(team->size, diagnostics)) return;
  if (team->size.value < 1 || team->size.value > ir::kMaxTeamSize) {
    diagnostics.report(
        DiagKind::SettingOutOfRange, team->size.range,
        {"TEAM", "between 1 and " + std::to_string(ir::kMaxTeamSize), team->size.text});
    return;
  }
  settings.team_size = static_cast<int>(team->size.value);
  settings.team_size_known = true;
}

// commTimeoutDecl : COMM_TIMEOUT NUMBER
void check_comm_timeout(SemanticModel& model, diag::Diagnostics& diagnostics) {
  const ast::CommTimeoutSetting* timeout =
      first_setting(model.playbook->comm_timeouts, "COMM_TIMEOUT", diagnostics);
  if (timeout == nullptr || !readable(timeout->seconds)) return;
  // A robot that waits more than a minute for its leader has in effect no fallback.
  constexpr double kMaxCommTimeout = 60;
  const double seconds = timeout->seconds.value;
  if (seconds <= 0 || seconds > kMaxCommTimeout) {
    diagnostics.report(DiagKind::SettingOutOfRange, timeout->seconds.range,
                       {"COMM_TIMEOUT", "greater than 0 and at most 60", timeout->seconds.text});
    return;
  }
  model.settings.comm_timeout = seconds;
}

// coordinationDecl : COORDINATION NAME (HYSTERESIS NUMBER)?
void check_coordination(SemanticModel& model, diag::Diagnostics& diagnostics) {
  const ast::CoordinationSetting* coordination =
      first_setting(model.playbook->coordinations, "COORDINATION", diagnostics);
  if (coordination == nullptr) return;
  if (const auto scheme = ir::find_scheme(coordination->scheme.text)) {
    model.settings.scheme = *scheme;
  } else {
    diagnostics.report(DiagKind::UnknownCoordination, coordination->scheme.range,
                       {coordination->scheme.text, quoted_names(ir::all_schemes())});
  }
  if (!coordination->hysteresis || !readable(*coordination->hysteresis)) return;
  const ast::Number& band = *coordination->hysteresis;
  if (band.value < 0) {
    diagnostics.report(DiagKind::SettingOutOfRange, band.range,
                       {"HYSTERESIS", "at least 0", band.text});
    return;
  }
  model.settings.greedy_hysteresis = band.value;
}

// leaderDecl : LEADER (NAME | NUMBER). After TEAM and COORDINATION, which it is checked against.
void check_leader(SemanticModel& model, diag::Diagnostics& diagnostics) {
  Settings& settings = model.settings;
  const ast::LeaderSetting* leader = first_setting(model.playbook->leaders, "LEADER", diagnostics);
  if (leader == nullptr) return;
  // Only the play-based scheme has a leader; under the others every robot decides for itself.
  if (settings.scheme != ir::Scheme::PlayBased) {
    diagnostics.report(DiagKind::LeaderUnused, leader->range,
                       {std::string(ir::name(settings.scheme))});
  }
  if (leader->rule) {
    if (leader->rule->text != "lowest") {
      diagnostics.report(DiagKind::UnknownLeader, leader->rule->range, {leader->rule->text});
    }
    return;  // `lowest`: the election, the default
  }
  const ast::Number& robot = *leader->robot;
  if (!expect_whole(robot, diagnostics)) return;
  const double robots = settings.team_size_known ? settings.team_size : ir::kMaxTeamSize;
  if (robot.value < 1 || robot.value > robots) {
    if (settings.team_size_known) {
      diagnostics.report(DiagKind::LeaderRobotOutOfRange, robot.range,
                         {robot.text, std::to_string(settings.team_size)});
    }
    return;
  }
  settings.fixed_leader = static_cast<int>(robot.value);
}

// SELECTION weighted and ADAPT need a leader that selects plays, the play-based scheme's.
void require_play_scheme(const Settings& settings, std::string_view what, diag::SourceRange range,
                         diag::Diagnostics& diagnostics) {
  std::string reason;
  switch (settings.scheme) {
    case ir::Scheme::PlayBased:
      return;
    case ir::Scheme::Greedy:
      reason = "the `greedy` scheme has no plays to select";
      break;
    case ir::Scheme::UtilityBased:
      reason = "under `utility` every robot selects for itself, so no leader draws and adapts";
      break;
  }
  diagnostics.report(DiagKind::NeedsPlayScheme, range, {std::string(what), reason});
}

// selectionDecl : SELECTION NAME. After COORDINATION, which it is checked against.
void check_selection(SemanticModel& model, diag::Diagnostics& diagnostics) {
  const ast::SelectionSetting* selection =
      first_setting(model.playbook->selections, "SELECTION", diagnostics);
  if (selection == nullptr) return;
  const auto mode = ir::find_selection(selection->mode.text);
  if (!mode) {
    diagnostics.report(DiagKind::UnknownSelection, selection->mode.range,
                       {selection->mode.text, quoted_names(ir::all_selections())});
    return;
  }
  model.settings.selection = *mode;
  if (*mode == ir::Selection::Weighted) {
    require_play_scheme(model.settings, "SELECTION weighted", selection->range, diagnostics);
  }
}

// adaptDecl : ADAPT NAME adaptOption*. After COORDINATION, which it is checked against.
void check_adapt(SemanticModel& model, diag::Diagnostics& diagnostics) {
  Settings& settings = model.settings;
  const ast::AdaptSetting* adapt = first_setting(model.playbook->adapts, "ADAPT", diagnostics);
  if (adapt == nullptr) return;
  settings.adapt = adapt;
  ir::Adaptation& adaptation = settings.adaptation;
  adaptation.enabled = true;
  if (const auto rule = ir::find_update_rule(adapt->rule.text)) {
    adaptation.rule = *rule;
  } else {
    diagnostics.report(DiagKind::UnknownUpdateRule, adapt->rule.range,
                       {adapt->rule.text, quoted_names(ir::all_update_rules())});
  }

  // adaptOption : RATE NUMBER
  for (std::size_t i = 1; i < adapt->rates.size(); ++i) {
    report_repeat(diagnostics, DiagKind::DuplicateSetting, adapt->rates[i].range,
                  adapt->rates[0].range, {"RATE"});
  }
  if (!adapt->rates.empty() && readable(adapt->rates.front().rate)) {
    const ast::Number& rate = adapt->rates.front().rate;
    if (rate.value > 0 && rate.value <= 1) {
      adaptation.rate = rate.value;
    } else {
      diagnostics.report(DiagKind::SettingOutOfRange, rate.range,
                         {"RATE", "greater than 0 and at most 1", rate.text});
    }
  }

  // adaptOption : BOUNDS NUMBER NUMBER
  for (std::size_t i = 1; i < adapt->bounds.size(); ++i) {
    report_repeat(diagnostics, DiagKind::DuplicateSetting, adapt->bounds[i].range,
                  adapt->bounds[0].range, {"BOUNDS"});
  }
  if (!adapt->bounds.empty()) {
    const ast::BoundsOption& bounds = adapt->bounds.front();
    settings.bounds_known = false;
    if (readable(bounds.min) && readable(bounds.max)) {
      if (bounds.min.value > 0 && bounds.min.value < bounds.max.value) {
        adaptation.min_weight = bounds.min.value;
        adaptation.max_weight = bounds.max.value;
        settings.bounds = &bounds;
        settings.bounds_known = true;
      } else {
        diagnostics.report(DiagKind::BadBounds, bounds.range, {bounds.min.text, bounds.max.text});
      }
    }
  }
  require_play_scheme(settings, "ADAPT", adapt->range, diagnostics);
}

// outcomeDecl : OUTCOME NAME signedNumber. A built-in outcome word wins over a predicate of the
// same name.
void check_outcomes(SemanticModel& model, diag::Diagnostics& diagnostics) {
  std::unordered_map<std::string_view, const ast::OutcomeLine*> first_by_name;
  for (const ast::OutcomeLine& line : model.playbook->outcomes) {
    ir::Outcome outcome;
    outcome.reward = line.reward.value;
    if (const ir::OutcomeInfo* builtin = ir::find_outcome_word(line.outcome.text)) {
      outcome.kind = builtin->kind;
    } else if (const std::int32_t p = model.scope.find_predicate(line.outcome.text); p >= 0) {
      outcome.kind = ir::OutcomeKind::Predicate;
      outcome.predicate = p;
    } else {
      diag::Diagnostic& d =
          diagnostics.report(DiagKind::UnknownOutcome, line.outcome.range, {line.outcome.text});
      std::string words;
      for (const ir::OutcomeInfo& info : ir::all_outcomes()) {
        if (info.word.empty()) continue;
        if (!words.empty()) words += ", ";
        words += "`" + std::string(info.word) + "`";
      }
      diag::Diagnostics::add_note(d, DiagKind::BuiltinOutcomes, {}, {words + ", or a predicate"});
      continue;
    }
    const auto [first, inserted] = first_by_name.emplace(line.outcome.text, &line);
    if (!inserted) {
      report_repeat(diagnostics, DiagKind::OutcomeGivenTwice, line.range, first->second->range,
                    {line.outcome.text});
      continue;
    }
    model.settings.adaptation.outcomes.push_back(outcome);
  }
}

// defaultDecl : DEFAULT NAME
void check_default(SemanticModel& model, diag::Diagnostics& diagnostics) {
  Settings& settings = model.settings;
  const ast::DefaultSetting* default_play =
      first_setting(model.playbook->defaults, "DEFAULT", diagnostics);
  if (default_play != nullptr) {
    settings.default_play = model.scope.find_play(default_play->play.text);
    if (settings.default_play < 0) {
      report_unknown(model, DiagKind::UnknownPlay, default_play->play, diagnostics);
    }
    return;
  }
  if (model.scope.plays.empty()) return;
  settings.default_play = 0;
  settings.default_implicit = true;
  const ast::Name& first = model.scope.plays.front()->name;
  diagnostics.report(DiagKind::ImplicitDefault, first.range, {first.text});
}

// fixedDecl : FIXED NUMBER NAME
void check_fixed(SemanticModel& model, diag::Diagnostics& diagnostics) {
  Settings& settings = model.settings;
  std::array<const ast::Fixed*, ir::kMaxTeamSize + 1> first_by_robot{};
  int fixed_robots = 0;
  const ast::Fixed* last_valid = nullptr;
  for (const ast::Fixed& fixed : model.playbook->fixeds) {
    const std::int32_t role = model.scope.find_role(fixed.role.text);
    if (role < 0) report_unknown(model, DiagKind::UnknownRole, fixed.role, diagnostics);
    if (!expect_whole(fixed.robot, diagnostics)) continue;
    const double robot = fixed.robot.value;
    const double robots = settings.team_size_known ? settings.team_size : ir::kMaxTeamSize;
    if (robot < 1 || robot > robots) {
      if (settings.team_size_known) {
        diagnostics.report(DiagKind::FixedRobotOutOfRange, fixed.robot.range,
                           {fixed.robot.text, std::to_string(settings.team_size)});
      }
      continue;
    }
    const auto number = static_cast<std::size_t>(robot);
    if (first_by_robot[number] != nullptr) {
      report_repeat(diagnostics, DiagKind::FixedRobotTwice, fixed.robot.range,
                    first_by_robot[number]->range, {fixed.robot.text});
      continue;
    }
    first_by_robot[number] = &fixed;
    ++fixed_robots;
    last_valid = &fixed;
    if (role >= 0) settings.fixed.push_back({static_cast<std::int32_t>(number), role});
  }

  settings.assignable_known = settings.team_size_known;
  settings.assignable = settings.team_size - fixed_robots;
  if (settings.team_size_known && settings.assignable <= 0 && last_valid != nullptr) {
    diagnostics.report(DiagKind::NoRobotsToAssign, last_valid->range);
    settings.assignable_known = false;
  }
}

// forbidDecl : FORBID NAME ARROW NAME
void check_forbids(SemanticModel& model, diag::Diagnostics& diagnostics) {
  for (const ast::Forbid& forbid : model.playbook->forbids) {
    const std::int32_t from = model.scope.find_play(forbid.from.text);
    const std::int32_t to = model.scope.find_play(forbid.to.text);
    if (from < 0) report_unknown(model, DiagKind::UnknownPlay, forbid.from, diagnostics);
    if (to < 0) report_unknown(model, DiagKind::UnknownPlay, forbid.to, diagnostics);
    if (from < 0 || to < 0) continue;
    if (from == to) {
      diagnostics.report(DiagKind::ForbidSelf, forbid.range, {forbid.from.text});
      continue;
    }
    model.settings.forbids.push_back({from, to});
  }
}

// The index of `decl` in `list` when it is the declaration in scope for its name, else -1
// (a repeated declaration, or a prelude declaration the playbook replaced).
template <class Decl>
std::int32_t scope_slot(const std::vector<const Decl*>& list, std::int32_t index,
                        const Decl& decl) {
  if (index < 0 || list[static_cast<std::size_t>(index)] != &decl) return -1;
  return index;
}

// predicateDecl : PREDICATE NAME ASSIGN expr predicateOption*
void check_predicate(SemanticModel& model, const ast::Predicate& predicate, std::int32_t slot,
                     diag::Diagnostics& diagnostics) {
  PredicateInfo scratch;
  PredicateInfo& info = slot >= 0 ? model.predicates[static_cast<std::size_t>(slot)] : scratch;
  const Type type = check_expression(predicate.expr, ExprContext::Predicate, model,
                                     slot >= 0 ? &info.depends_on : nullptr, diagnostics);
  if (type != Type::Boolean && type != Type::Error) {
    diagnostics.report(DiagKind::NotAPredicate, predicate.expr.range,
                       {std::string(describe(type))});
  }

  // predicateOption : HYSTERESIS NUMBER
  info.has_hysteresis = !predicate.hysteresis.empty();
  for (std::size_t i = 1; i < predicate.hysteresis.size(); ++i) {
    report_repeat(diagnostics, DiagKind::DuplicateSetting, predicate.hysteresis[i].range,
                  predicate.hysteresis_range, {"HYSTERESIS"});
  }
  if (info.has_hysteresis && readable(predicate.hysteresis.front())) {
    const ast::Number& band = predicate.hysteresis.front();
    if (band.value > 0) {
      info.hysteresis = band.value;
    } else {
      diagnostics.report(DiagKind::SettingOutOfRange, band.range,
                         {"HYSTERESIS", "greater than 0", band.text});
    }
  }

  // predicateOption : HOLD NUMBER
  info.has_hold = !predicate.hold.empty();
  for (std::size_t i = 1; i < predicate.hold.size(); ++i) {
    report_repeat(diagnostics, DiagKind::DuplicateSetting, predicate.hold[i].range,
                  predicate.hold_range, {"HOLD"});
  }
  if (info.has_hold && readable(predicate.hold.front())) {
    const ast::Number& hold = predicate.hold.front();
    if (hold.value >= 0) {
      info.hold = hold.value;
    } else {
      diagnostics.report(DiagKind::SettingOutOfRange, hold.range,
                         {"HOLD", "at least 0", hold.text});
    }
  }
}

// regionClause : REGION signedNumber signedNumber signedNumber signedNumber
bool valid_region(const ast::Region& region) {
  const auto inside = [](double low, double high) { return -1 <= low && low < high && high <= 1; };
  return inside(region.x0.value, region.x1.value) && inside(region.y0.value, region.y1.value);
}

// roleDecl : ROLE NAME roleClause*
void check_role(SemanticModel& model, const ast::Role& role, std::int32_t slot,
                diag::Diagnostics& diagnostics) {
  RoleInfo scratch;
  RoleInfo& info = slot >= 0 ? model.roles[static_cast<std::size_t>(slot)] : scratch;

  // roleClause : BEHAVIOR NAME
  if (role.behaviors.empty()) {
    diagnostics.report(DiagKind::MissingBehavior, role.name.range, {role.name.text});
  } else if (const auto behavior = ir::find_behavior(role.behaviors.front().text)) {
    info.behavior = *behavior;
  } else {
    diagnostics.report(DiagKind::UnknownBehavior, role.behaviors.front().range,
                       {role.behaviors.front().text, quoted_names(ir::all_behaviors())});
  }
  for (std::size_t i = 1; i < role.behaviors.size(); ++i) {
    report_repeat(diagnostics, DiagKind::DirectiveGivenTwiceInRole, role.behavior_ranges[i],
                  role.behavior_ranges[0], {"BEHAVIOR", role.name.text});
  }

  // roleClause : REGION signedNumber signedNumber signedNumber signedNumber
  if (!role.regions.empty()) {
    const ast::Region& region = role.regions.front();
    const bool readable_region =
        readable(region.x0) && readable(region.y0) && readable(region.x1) && readable(region.y1);
    if (readable_region && valid_region(region)) {
      info.region = {region.x0.value, region.y0.value, region.x1.value, region.y1.value};
    } else if (readable_region) {
      diagnostics.report(DiagKind::RegionEmpty, region.range, {role.name.text});
    }
  }
  for (std::size_t i = 1; i < role.regions.size(); ++i) {
    report_repeat(diagnostics, DiagKind::DirectiveGivenTwiceInRole, role.regions[i].range,
                  role.regions[0].range, {"REGION", role.name.text});
  }

  // roleClause : UTILITY expr
  for (std::size_t i = 0; i < role.utilities.size(); ++i) {
    const ast::Expr& utility = role.utilities[i];
    const Type type = check_expression(utility, ExprContext::Utility, model, nullptr, diagnostics);
    if (i > 0) {
      report_repeat(diagnostics, DiagKind::DirectiveGivenTwiceInRole, role.utility_ranges[i],
                    role.utility_ranges[0], {"UTILITY", role.name.text});
      continue;
    }
    if (type != Type::Number && type != Type::Error) {
      diagnostics.report(DiagKind::NotANumber, utility.range, {std::string(describe(type))});
    }
    info.utility = &utility;
  }
}

// The role names of a ROLES, ORDER or FIXED line: each must be a role.
void check_role_names(const SemanticModel& model, const std::vector<ast::Name>& names,
                      diag::Diagnostics& diagnostics) {
  for (const ast::Name& name : names) {
    if (model.scope.find_role(name.text) < 0) {
      report_unknown(model, DiagKind::UnknownRole, name, diagnostics);
    }
  }
}

// playDirective : ROLES NUMBER NAME*
void check_roles_directive(const SemanticModel& model, const ast::Play& play,
                           const ast::RolesDirective& roles, PlayInfo& info,
                           diag::Diagnostics& diagnostics) {
  const Settings& settings = model.settings;
  check_role_names(model, roles.roles, diagnostics);
  if (!expect_whole(roles.count, diagnostics)) return;
  const double k = roles.count.value;
  if (static_cast<double>(roles.roles.size()) != k) {
    diagnostics.report(DiagKind::RolesCountMismatch, roles.range,
                       {roles.count.text, std::to_string(roles.roles.size())});
  }
  if (settings.assignable_known && (k < 1 || k > settings.assignable)) {
    diagnostics.report(DiagKind::RolesCountOutOfRange, roles.count.range,
                       {roles.count.text, std::to_string(settings.assignable), play.name.text});
    return;
  }
  if (k < 1 || k > ir::kMaxTeamSize) return;  // the team's size is unknown: nothing more to say
  const ast::RolesDirective*& first = info.roles_by_count[static_cast<std::size_t>(k)];
  if (first != nullptr) {
    report_repeat(diagnostics, DiagKind::RolesGivenTwice, roles.range, first->range,
                  {roles.count.text, play.name.text});
    return;
  }
  first = &roles;
}

// playDecl : PLAY NAME playDirective*
void check_play(const SemanticModel& model, const ast::Play& play, PlayInfo& info,
                diag::Diagnostics& diagnostics) {
  const Settings& settings = model.settings;

  // playDirective : WEIGHT signedNumber
  if (!play.weights.empty() && readable(play.weights.front().weight)) {
    info.weight = play.weights.front().weight.value;
  }
  for (std::size_t i = 1; i < play.weights.size(); ++i) {
    report_repeat(diagnostics, DiagKind::DirectiveGivenTwice, play.weights[i].range,
                  play.weights[0].range, {"WEIGHT", play.name.text});
  }

  // playDirective : DURATION NUMBER
  if (!play.durations.empty() && readable(play.durations.front().seconds)) {
    const ast::Number& seconds = play.durations.front().seconds;
    if (seconds.value > 0) {
      info.duration = seconds.value;
    } else {
      diagnostics.report(DiagKind::SettingOutOfRange, seconds.range,
                         {"DURATION", "greater than 0", seconds.text});
    }
  }
  for (std::size_t i = 1; i < play.durations.size(); ++i) {
    report_repeat(diagnostics, DiagKind::DirectiveGivenTwice, play.durations[i].range,
                  play.durations[0].range, {"DURATION", play.name.text});
  }

  // playDirective : APPLICABLE literal+ ;  literal : BANG? NAME
  for (const ast::Applicable& line : play.applicable) {
    for (const ast::Literal& literal : line.literals) {
      if (model.scope.find_predicate(literal.predicate.text) < 0) {
        report_unknown(model, DiagKind::UnknownPredicate, literal.predicate, diagnostics);
      }
    }
  }

  for (const ast::RolesDirective& roles : play.roles) {
    check_roles_directive(model, play, roles, info, diagnostics);
  }

  // playDirective : ORDER NAME+
  for (std::size_t i = 0; i < play.orders.size(); ++i) {
    const ast::OrderDirective& order = play.orders[i];
    check_role_names(model, order.roles, diagnostics);
    if (i > 0) {
      report_repeat(diagnostics, DiagKind::DirectiveGivenTwice, order.range, play.orders[0].range,
                    {"ORDER", play.name.text});
      continue;
    }
    info.order = &order;
    if (settings.assignable_known &&
        order.roles.size() < static_cast<std::size_t>(settings.assignable)) {
      diagnostics.report(DiagKind::OrderTooShort, order.range,
                         {std::to_string(order.roles.size()), std::to_string(settings.assignable)});
    }
  }

  if (!play.roles.empty() && !play.orders.empty()) {
    diagnostics.report(DiagKind::RolesAndOrder, play.name.range, {play.name.text});
  }

  // Every count of assignable robots needs its ROLES, unless an ORDER serves them all.
  if (!settings.assignable_known || (play.roles.empty() && !play.orders.empty())) return;
  std::string missing;
  for (int k = 1; k <= settings.assignable; ++k) {
    if (info.roles_by_count[static_cast<std::size_t>(k)] != nullptr) continue;
    if (!missing.empty()) missing += "`, `ROLES ";
    missing += std::to_string(k);
  }
  if (!missing.empty()) {
    diagnostics.report(DiagKind::RolesMissing, play.name.range, {play.name.text, missing});
  }
}

}  // namespace

void check_settings(SemanticModel& model, diag::Diagnostics& diagnostics) {
  check_team(model, diagnostics);
  check_comm_timeout(model, diagnostics);
  check_coordination(model, diagnostics);
  check_leader(model, diagnostics);
  check_selection(model, diagnostics);
  check_adapt(model, diagnostics);
  check_outcomes(model, diagnostics);
  check_default(model, diagnostics);
  check_fixed(model, diagnostics);
  check_forbids(model, diagnostics);
}

void check_predicates(SemanticModel& model, diag::Diagnostics& diagnostics) {
  model.predicates.assign(model.scope.predicates.size(), PredicateInfo{});
  for (const ast::Playbook* file : {model.prelude, model.playbook}) {
    for (const ast::Predicate& predicate : file->predicates) {
      const std::int32_t slot = scope_slot(
          model.scope.predicates, model.scope.find_predicate(predicate.name.text), predicate);
      // A replaced prelude declaration is not part of this compilation.
      if (slot < 0 && file == model.prelude) continue;
      check_predicate(model, predicate, slot, diagnostics);
    }
  }
}

void check_roles(SemanticModel& model, diag::Diagnostics& diagnostics) {
  model.roles.assign(model.scope.roles.size(), RoleInfo{});
  for (const ast::Playbook* file : {model.prelude, model.playbook}) {
    for (const ast::Role& role : file->roles) {
      const std::int32_t slot =
          scope_slot(model.scope.roles, model.scope.find_role(role.name.text), role);
      if (slot < 0 && file == model.prelude) continue;
      check_role(model, role, slot, diagnostics);
    }
  }
}

void check_plays(SemanticModel& model, diag::Diagnostics& diagnostics) {
  model.plays.assign(model.scope.plays.size(), PlayInfo{});
  for (const ast::Play& play : model.playbook->plays) {
    const std::int32_t slot =
        scope_slot(model.scope.plays, model.scope.find_play(play.name.text), play);
    PlayInfo scratch;
    check_play(model, play, slot >= 0 ? model.plays[static_cast<std::size_t>(slot)] : scratch,
               diagnostics);
  }
}

void check_adaptation(const SemanticModel& model, diag::Diagnostics& diagnostics) {
  const Settings& settings = model.settings;
  const ast::AdaptSetting* adapt = settings.adapt;
  if (adapt == nullptr) return;
  // The leader broadcasts every play's weight with the play, in a message of fixed size.
  if (model.scope.plays.size() > static_cast<std::size_t>(ir::kMaxAdaptivePlays)) {
    diagnostics.report(
        DiagKind::TooManyAdaptivePlays, adapt->range,
        {std::to_string(ir::kMaxAdaptivePlays), std::to_string(model.scope.plays.size())});
  }
  if (!settings.bounds_known) return;
  const double low = settings.adaptation.min_weight;
  const double high = settings.adaptation.max_weight;
  // As written, or the IR's defaults in their shortest form.
  const auto shortest = [](double value) {
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return std::string(buffer.data(), result.ptr);
  };
  const std::string low_text =
      settings.bounds != nullptr ? settings.bounds->min.text : shortest(low);
  const std::string high_text =
      settings.bounds != nullptr ? settings.bounds->max.text : shortest(high);
  for (std::size_t i = 0; i < model.scope.plays.size(); ++i) {
    const double weight = model.plays[i].weight;
    if (ir::within_bounds(settings.adaptation, weight)) continue;
    const ast::Play& play = *model.scope.plays[i];
    const bool written = !play.weights.empty();
    diag::Diagnostic& d = diagnostics.report(
        DiagKind::WeightOutsideBounds, written ? play.weights.front().range : play.name.range,
        {play.name.text, written ? play.weights.front().weight.text : "1", low_text, high_text});
    if (settings.bounds != nullptr) {
      diag::Diagnostics::add_note(d, DiagKind::BoundsGivenHere, settings.bounds->range);
    } else {
      diag::Diagnostics::add_note(d, DiagKind::DefaultBounds, adapt->range, {low_text, high_text});
    }
  }
}

}  // namespace huddle::sema
