#include "ir/ir_json.h"

#include <cstdint>
#include <exception>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <span>
#include <utility>

#include "ir/features.h"
#include "ir/names.h"

namespace huddle::ir {

using ordered_json = nlohmann::ordered_json;
using json = nlohmann::json;

// --- Writing: to_json for every IR struct, in the namespace of the structs (nlohmann finds them
// by argument-dependent lookup), keys in the order docs/ir.md gives.

void to_json(ordered_json& j, const Node& node) {
  j = ordered_json::object();
  j["op"] = name(node.op);
  j["type"] = name(node.type);
  switch (node.op) {
    case Op::Constant:
      if (node.type == ValueType::Boolean) {
        j["value"] = node.constant != 0;
      } else if (node.type == ValueType::Possession &&
                 (node.constant == 0 || node.constant == 1 || node.constant == 2)) {
        j["value"] = name(static_cast<PossessionValue>(static_cast<int>(node.constant)));
      } else {
        j["value"] = node.constant;
      }
      break;
    case Op::Feature:
      j["feature"] = name(node.feature);
      break;
    case Op::Predicate:
      j["index"] = node.index;
      break;
    default:
      break;
  }
  const int arity = is_valid(node.op) ? info(node.op).arity : 0;
  if (arity >= 1) j["a"] = node.a;
  if (arity >= 2) j["b"] = node.b;
  if (arity >= 3) j["c"] = node.c;
  if (is_valid(node.op) && info(node.op).comparison && node.band != 0) {
    j["band"] = node.band;
    j["slot"] = node.slot;
  }
}

void to_json(ordered_json& j, const Expr& expr) {
  j = ordered_json::object();
  j["type"] = name(expr.type);
  j["state_slots"] = expr.state_slots;
  j["nodes"] = expr.nodes;
}

void to_json(ordered_json& j, const Predicate& predicate) {
  j = ordered_json::object();
  j["name"] = predicate.name;
  j["hysteresis"] = predicate.hysteresis;
  j["hold"] = predicate.hold;
  j["expr"] = predicate.expr;
}

void to_json(ordered_json& j, const Region& region) {
  j = ordered_json{{"x0", region.x0}, {"y0", region.y0}, {"x1", region.x1}, {"y1", region.y1}};
}

void to_json(ordered_json& j, const Role& role) {
  j = ordered_json::object();
  j["name"] = role.name;
  j["behavior"] = name(role.behavior);
  j["region"] = role.region;
  j["utility"] = role.utility;
}

void to_json(ordered_json& j, const Literal& literal) {
  j = ordered_json{{"predicate", literal.predicate}, {"negated", literal.negated}};
}

void to_json(ordered_json& j, const Play& play) {
  j = ordered_json::object();
  j["name"] = play.name;
  j["weight"] = play.weight;
  j["duration"] = play.duration;
  j["applicable"] = play.applicable;
  j["form"] = name(play.form);
  j["order"] = play.order;
  j["roles_for_count"] = play.roles_for_count;
}

void to_json(ordered_json& j, const Fixed& fixed) {
  j = ordered_json{{"robot", fixed.robot}, {"role", fixed.role}};
}

void to_json(ordered_json& j, const Forbid& forbid) {
  j = ordered_json{{"from", forbid.from}, {"to", forbid.to}};
}

void to_json(ordered_json& j, const Outcome& outcome) {
  j = ordered_json::object();
  j["kind"] = name(outcome.kind);
  // A predicate index, as literals and nodes refer to predicates; null for the other kinds.
  if (outcome.kind == OutcomeKind::Predicate) {
    j["predicate"] = outcome.predicate;
  } else {
    j["predicate"] = nullptr;
  }
  j["reward"] = outcome.reward;
}

void to_json(ordered_json& j, const Adaptation& adaptation) {
  j = ordered_json::object();
  j["enabled"] = adaptation.enabled;
  j["rule"] = name(adaptation.rule);
  j["rate"] = adaptation.rate;
  j["min_weight"] = adaptation.min_weight;
  j["max_weight"] = adaptation.max_weight;
  j["outcomes"] = adaptation.outcomes;
}

void to_json(ordered_json& j, const Playbook& playbook) {
  j = ordered_json::object();
  j["ir_version"] = playbook.ir_version;
  j["source"] = playbook.source;
  j["team_size"] = playbook.team_size;
  j["scheme"] = name(playbook.scheme);
  j["default_play"] = playbook.default_play;
  j["comm_timeout"] = playbook.comm_timeout;
  j["fixed_leader"] = playbook.fixed_leader;
  j["greedy_hysteresis"] = playbook.greedy_hysteresis;
  j["selection"] = name(playbook.selection);
  j["adaptation"] = playbook.adaptation;
  j["fixed"] = playbook.fixed;
  j["forbidden"] = playbook.forbidden;
  j["predicates"] = playbook.predicates;
  j["roles"] = playbook.roles;
  j["plays"] = playbook.plays;
}

namespace {

// --- The printer: nlohmann's own indentation puts every number of a node on a line of its own,
// so the containers are laid out here and only scalars are left to nlohmann (its strings are
// escaped, its doubles are the shortest text that reads back as the same double).

std::string scalar_text(const ordered_json& value) {
  // `replace` rather than throwing on a name that is not UTF-8: the writer never throws.
  return value.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

bool is_flat(const ordered_json& container) {
  for (const auto& element : container) {
    if (element.is_structured()) return false;
  }
  return true;
}

void print(std::string& out, const ordered_json& value, int indent) {
  if (!value.is_structured()) {
    out += scalar_text(value);
    return;
  }
  const bool object = value.is_object();
  const char open = object ? '{' : '[';
  const char close = object ? '}' : ']';
  if (value.empty()) {
    out += open;
    out += close;
    return;
  }
  const bool flat = is_flat(value);
  out += open;
  bool first = true;
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (!first) out += flat ? ", " : ",";
    first = false;
    if (!flat) {
      out += '\n';
      out.append(static_cast<std::size_t>(indent + 2), ' ');
    }
    if (object) {
      out += scalar_text(ordered_json(it.key()));
      out += ": ";
    }
    print(out, *it, indent + 2);
  }
  if (!flat) {
    out += '\n';
    out.append(static_cast<std::size_t>(indent), ' ');
  }
  out += close;
}

// --- Reading: the JSON form into the structs, every error with the JSON pointer of its place.

std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::string:
      return "a string";
    case json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "the number " + value.dump();
    default:
      return "a " + std::string(value.type_name());
  }
}

std::string ticked(std::string_view text) { return "`" + std::string(text) + "`"; }

std::string at(const std::string& pointer, std::string_view key) {
  return pointer + "/" + escape_pointer_token(key);
}
std::string at(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

template <typename Names>
std::string list_names(const Names& names) {
  std::string text;
  for (const auto& entry : names) {
    if (!text.empty()) text += ", ";
    text += entry.name;
  }
  return text;
}

class Reader {
 public:
  explicit Reader(std::vector<IrError>& errors) : errors_(errors) {}

  void error(std::string pointer, std::string message) {
    add_ir_error(errors_, std::move(pointer), std::move(message));
  }

  // Checks that `value` is an object whose keys are all in `required` or `optional`, and that
  // every `required` key is there. Returns false (after an error) when it is not an object.
  bool object(const json& value, const std::string& pointer,
              std::initializer_list<std::string_view> required,
              std::initializer_list<std::string_view> optional = {}) {
    if (!value.is_object()) {
      error(pointer, "expected an object, found " + describe(value));
      return false;
    }
    for (auto it = value.begin(); it != value.end(); ++it) {
      bool known = false;
      for (std::string_view key : required) known |= it.key() == key;
      for (std::string_view key : optional) known |= it.key() == key;
      if (!known) error(at(pointer, it.key()), "unknown key " + ticked(it.key()));
    }
    for (std::string_view key : required) {
      if (!value.contains(key)) error(at(pointer, key), "required, but missing");
    }
    return true;
  }

  // Calls read(element, its pointer) when the object has `key`.
  template <typename Read>
  void field(const json& object, const std::string& pointer, std::string_view key, Read&& read) {
    auto it = object.find(key);
    if (it != object.end()) read(*it, at(pointer, key));
  }

  void read(const json& value, const std::string& pointer, std::int32_t& out) {
    if (value.is_number_unsigned()) {
      const auto number = value.get<std::uint64_t>();
      if (number <= static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max())) {
        out = static_cast<std::int32_t>(number);
        return;
      }
    } else if (value.is_number_integer()) {
      const auto number = value.get<std::int64_t>();
      if (number >= std::numeric_limits<std::int32_t>::min() &&
          number <= std::numeric_limits<std::int32_t>::max()) {
        out = static_cast<std::int32_t>(number);
        return;
      }
    } else {
      error(pointer, "expected an integer, found " + describe(value));
      return;
    }
    error(pointer, "integer " + value.dump() + " out of range");
  }

  void read(const json& value, const std::string& pointer, double& out) {
    if (!value.is_number()) {
      error(pointer, "expected a number, found " + describe(value));
      return;
    }
    out = value.get<double>();  // finiteness is validate()'s to check, with the field's name
  }

  void read(const json& value, const std::string& pointer, bool& out) {
    if (!value.is_boolean()) {
      error(pointer, "expected true or false, found " + describe(value));
      return;
    }
    out = value.get<bool>();
  }

  void read(const json& value, const std::string& pointer, std::string& out) {
    if (!value.is_string()) {
      error(pointer, "expected a string, found " + describe(value));
      return;
    }
    out = value.get<std::string>();
  }

  // An enumeration by name: `find` is names.h's find_…, `names` its all_… table.
  template <typename Enum, typename Find, typename Names>
  void read_enum(const json& value, const std::string& pointer, Enum& out, Find find,
                 const Names& names, std::string_view what) {
    if (!value.is_string()) {
      error(pointer, "expected a " + std::string(what) + " name, found " + describe(value));
      return;
    }
    const auto& text = value.get_ref<const std::string&>();
    if (auto found = find(text)) {
      out = *found;
    } else {
      error(pointer, "unknown " + std::string(what) + " " + ticked(text) + " (expected one of " +
                         list_names(names) + ")");
    }
  }

  template <typename T, typename ReadElement>
  void read_array(const json& value, const std::string& pointer, std::vector<T>& out,
                  ReadElement&& read_element) {
    if (!value.is_array()) {
      error(pointer, "expected an array, found " + describe(value));
      return;
    }
    out.resize(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) read_element(value[i], at(pointer, i), out[i]);
  }

  template <typename T>
  void read_array(const json& value, const std::string& pointer, std::vector<T>& out) {
    read_array(value, pointer, out,
               [this](const json& element, const std::string& element_pointer, T& target) {
                 read(element, element_pointer, target);
               });
  }

  // --- The IR's objects.

  void read(const json& value, const std::string& pointer, Node& node) {
    if (!value.is_object()) {
      error(pointer, "expected a node object, found " + describe(value));
      return;
    }
    auto op_it = value.find("op");
    if (op_it == value.end()) {
      error(at(pointer, "op"), "required, but missing");
      return;
    }
    if (!op_it->is_string()) {
      error(at(pointer, "op"), "expected an op name, found " + describe(*op_it));
      return;
    }
    const OpInfo* op = find_op(op_it->get_ref<const std::string&>());
    if (op == nullptr) {
      std::string names;
      for (const OpInfo& entry : all_ops())
        names += (names.empty() ? "" : ", ") + std::string(entry.name);
      error(at(pointer, "op"), "unknown op " + ticked(op_it->get_ref<const std::string&>()) +
                                   " (expected one of " + names + ")");
      return;
    }
    node.op = op->op;

    // The keys this op uses: docs/ir.md's table.
    static constexpr std::string_view kOperands[] = {"a", "b", "c"};
    std::vector<std::string_view> required = {"op", "type"};
    switch (node.op) {
      case Op::Constant:
        required.push_back("value");
        break;
      case Op::Feature:
        required.push_back("feature");
        break;
      case Op::Predicate:
        required.push_back("index");
        break;
      default:
        break;
    }
    for (int i = 0; i < op->arity; ++i) required.push_back(kOperands[i]);
    std::vector<std::string_view> optional;
    if (op->comparison) optional = {"band", "slot"};
    check_keys(value, pointer, required, optional, op->name);

    field(value, pointer, "type", [&](const json& v, const std::string& p) {
      read_enum(v, p, node.type, find_value_type, all_value_types(), "value type");
    });
    field(value, pointer, "feature", [&](const json& v, const std::string& p) {
      if (!v.is_string()) {
        error(p, "expected a feature name, found " + describe(v));
      } else if (const FeatureInfo* feature = find_feature(v.get_ref<const std::string&>())) {
        node.feature = feature->feature;
      } else {
        error(p, "unknown feature " + ticked(v.get_ref<const std::string&>()) +
                     " (expected one of " + list_feature_names() + ")");
      }
    });
    field(value, pointer, "index",
          [&](const json& v, const std::string& p) { read(v, p, node.index); });
    if (node.op == Op::Constant) {
      field(value, pointer, "value",
            [&](const json& v, const std::string& p) { read_constant(v, p, node); });
    }
    field(value, pointer, "a", [&](const json& v, const std::string& p) { read(v, p, node.a); });
    field(value, pointer, "b", [&](const json& v, const std::string& p) { read(v, p, node.b); });
    field(value, pointer, "c", [&](const json& v, const std::string& p) { read(v, p, node.c); });
    if (op->comparison) {
      const bool has_band = value.contains("band");
      const bool has_slot = value.contains("slot");
      if (has_band != has_slot) {
        error(at(pointer, has_band ? "slot" : "band"),
              "`band` and `slot` come together: required, but missing");
      }
      field(value, pointer, "band", [&](const json& v, const std::string& p) {
        read(v, p, node.band);
        if (v.is_number() && !(node.band > 0)) {
          error(p, "a band is > 0 (leave `band` and `slot` out for a plain comparison), found " +
                       v.dump());
        }
      });
      field(value, pointer, "slot",
            [&](const json& v, const std::string& p) { read(v, p, node.slot); });
    }
  }

  void check_keys(const json& value, const std::string& pointer,
                  const std::vector<std::string_view>& required,
                  const std::vector<std::string_view>& optional, std::string_view op) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      bool known = false;
      for (std::string_view key : required) known |= it.key() == key;
      for (std::string_view key : optional) known |= it.key() == key;
      if (!known) {
        error(at(pointer, it.key()),
              "key " + ticked(it.key()) + " is not used by a " + ticked(op) + " node");
      }
    }
    for (std::string_view key : required) {
      if (!value.contains(key)) error(at(pointer, key), "required, but missing");
    }
  }

  static std::string list_feature_names() {
    std::string names;
    for (const FeatureInfo& feature : all_features()) {
      if (!names.empty()) names += ", ";
      names += feature.name;
    }
    return names;
  }

  // A constant's JSON form follows its type: a number, true/false, or a possession's name.
  void read_constant(const json& value, const std::string& pointer, Node& node) {
    switch (node.type) {
      case ValueType::Boolean: {
        bool flag = false;
        read(value, pointer, flag);
        node.constant = flag ? 1 : 0;
        break;
      }
      case ValueType::Possession: {
        if (!value.is_string()) {
          error(pointer, "expected a possession (" + list_names(all_possession_values()) +
                             "), found " + describe(value));
        } else if (const PossessionInfo* possession =
                       find_possession(value.get_ref<const std::string&>())) {
          node.constant = static_cast<double>(possession->value);
        } else {
          error(pointer, "unknown possession " + ticked(value.get_ref<const std::string&>()) +
                             " (expected one of " + list_names(all_possession_values()) + ")");
        }
        break;
      }
      case ValueType::Number:
      case ValueType::Point:
        read(value, pointer, node.constant);
        break;
    }
  }

  void read(const json& value, const std::string& pointer, Expr& expr) {
    if (!object(value, pointer, {"type", "state_slots", "nodes"})) return;
    field(value, pointer, "type", [&](const json& v, const std::string& p) {
      read_enum(v, p, expr.type, find_value_type, all_value_types(), "value type");
    });
    field(value, pointer, "state_slots",
          [&](const json& v, const std::string& p) { read(v, p, expr.state_slots); });
    field(value, pointer, "nodes",
          [&](const json& v, const std::string& p) { read_array(v, p, expr.nodes); });
  }

  void read(const json& value, const std::string& pointer, Predicate& predicate) {
    if (!object(value, pointer, {"name", "hysteresis", "hold", "expr"})) return;
    field(value, pointer, "name",
          [&](const json& v, const std::string& p) { read(v, p, predicate.name); });
    field(value, pointer, "hysteresis",
          [&](const json& v, const std::string& p) { read(v, p, predicate.hysteresis); });
    field(value, pointer, "hold",
          [&](const json& v, const std::string& p) { read(v, p, predicate.hold); });
    field(value, pointer, "expr",
          [&](const json& v, const std::string& p) { read(v, p, predicate.expr); });
  }

  void read(const json& value, const std::string& pointer, Region& region) {
    if (!object(value, pointer, {"x0", "y0", "x1", "y1"})) return;
    field(value, pointer, "x0",
          [&](const json& v, const std::string& p) { read(v, p, region.x0); });
    field(value, pointer, "y0",
          [&](const json& v, const std::string& p) { read(v, p, region.y0); });
    field(value, pointer, "x1",
          [&](const json& v, const std::string& p) { read(v, p, region.x1); });
    field(value, pointer, "y1",
          [&](const json& v, const std::string& p) { read(v, p, region.y1); });
  }

  void read(const json& value, const std::string& pointer, Role& role) {
    if (!object(value, pointer, {"name", "behavior", "region", "utility"})) return;
    field(value, pointer, "name",
          [&](const json& v, const std::string& p) { read(v, p, role.name); });
    field(value, pointer, "behavior", [&](const json& v, const std::string& p) {
      read_enum(v, p, role.behavior, find_behavior, all_behaviors(), "behavior");
    });
    field(value, pointer, "region",
          [&](const json& v, const std::string& p) { read(v, p, role.region); });
    field(value, pointer, "utility",
          [&](const json& v, const std::string& p) { read(v, p, role.utility); });
  }

  void read(const json& value, const std::string& pointer, Literal& literal) {
    if (!object(value, pointer, {"predicate", "negated"})) return;
    field(value, pointer, "predicate",
          [&](const json& v, const std::string& p) { read(v, p, literal.predicate); });
    field(value, pointer, "negated",
          [&](const json& v, const std::string& p) { read(v, p, literal.negated); });
  }

  void read(const json& value, const std::string& pointer, std::vector<Literal>& conjunction) {
    read_array(value, pointer, conjunction);
  }

  void read(const json& value, const std::string& pointer, std::vector<std::int32_t>& indices) {
    read_array(value, pointer, indices);
  }

  void read(const json& value, const std::string& pointer, Play& play) {
    if (!object(value, pointer,
                {"name", "weight", "duration", "applicable", "form", "order", "roles_for_count"})) {
      return;
    }
    field(value, pointer, "name",
          [&](const json& v, const std::string& p) { read(v, p, play.name); });
    field(value, pointer, "weight",
          [&](const json& v, const std::string& p) { read(v, p, play.weight); });
    field(value, pointer, "duration",
          [&](const json& v, const std::string& p) { read(v, p, play.duration); });
    field(value, pointer, "applicable",
          [&](const json& v, const std::string& p) { read_array(v, p, play.applicable); });
    field(value, pointer, "form", [&](const json& v, const std::string& p) {
      read_enum(v, p, play.form, find_role_form, all_role_forms(), "role form");
    });
    field(value, pointer, "order",
          [&](const json& v, const std::string& p) { read_array(v, p, play.order); });
    field(value, pointer, "roles_for_count",
          [&](const json& v, const std::string& p) { read_array(v, p, play.roles_for_count); });
  }

  void read(const json& value, const std::string& pointer, Outcome& outcome) {
    if (!object(value, pointer, {"kind", "predicate", "reward"})) return;
    field(value, pointer, "kind", [&](const json& v, const std::string& p) {
      read_enum(v, p, outcome.kind, find_outcome_kind, all_outcomes(), "outcome kind");
    });
    // An index for a `predicate` outcome, null for the others (validate checks which is which).
    field(value, pointer, "predicate", [&](const json& v, const std::string& p) {
      if (v.is_null()) {
        outcome.predicate = -1;
      } else if (v.is_number_integer()) {
        read(v, p, outcome.predicate);
      } else {
        error(p, "expected a predicate index or null, found " + describe(v));
      }
    });
    field(value, pointer, "reward",
          [&](const json& v, const std::string& p) { read(v, p, outcome.reward); });
  }

  void read(const json& value, const std::string& pointer, Adaptation& adaptation) {
    if (!object(value, pointer,
                {"enabled", "rule", "rate", "min_weight", "max_weight", "outcomes"})) {
      return;
    }
    field(value, pointer, "enabled",
          [&](const json& v, const std::string& p) { read(v, p, adaptation.enabled); });
    field(value, pointer, "rule", [&](const json& v, const std::string& p) {
      read_enum(v, p, adaptation.rule, find_update_rule, all_update_rules(), "update rule");
    });
    field(value, pointer, "rate",
          [&](const json& v, const std::string& p) { read(v, p, adaptation.rate); });
    field(value, pointer, "min_weight",
          [&](const json& v, const std::string& p) { read(v, p, adaptation.min_weight); });
    field(value, pointer, "max_weight",
          [&](const json& v, const std::string& p) { read(v, p, adaptation.max_weight); });
    field(value, pointer, "outcomes",
          [&](const json& v, const std::string& p) { read_array(v, p, adaptation.outcomes); });
  }

  void read(const json& value, const std::string& pointer, Fixed& fixed) {
    if (!object(value, pointer, {"robot", "role"})) return;
    field(value, pointer, "robot",
          [&](const json& v, const std::string& p) { read(v, p, fixed.robot); });
    field(value, pointer, "role",
          [&](const json& v, const std::string& p) { read(v, p, fixed.role); });
  }

  void read(const json& value, const std::string& pointer, Forbid& forbid) {
    if (!object(value, pointer, {"from", "to"})) return;
    field(value, pointer, "from",
          [&](const json& v, const std::string& p) { read(v, p, forbid.from); });
    field(value, pointer, "to",
          [&](const json& v, const std::string& p) { read(v, p, forbid.to); });
  }

  // The document. ir_version is read first, and a version this build does not read stops the
  // reading: the rest may mean something else.
  void read_playbook(const json& value, Playbook& playbook) {
    if (!value.is_object()) {
      error("", "expected the IR's JSON object, found " + describe(value));
      return;
    }
    auto version = value.find("ir_version");
    if (version == value.end()) {
      error("/ir_version", "required, but missing (this build reads ir_version " +
                               std::to_string(kIrVersion) + ")");
      return;
    }
    std::int32_t ir_version = -1;
    const std::size_t errors_before = errors_.size();
    read(*version, "/ir_version", ir_version);
    if (errors_.size() != errors_before) return;
    if (ir_version != kIrVersion) {
      error("/ir_version", "ir_version " + std::to_string(ir_version) +
                               " is not supported (this build reads " + std::to_string(kIrVersion) +
                               ")");
      return;
    }
    playbook.ir_version = ir_version;

    const std::string root;
    if (!object(value, root,
                {"ir_version", "source", "team_size", "scheme", "default_play", "comm_timeout",
                 "fixed_leader", "greedy_hysteresis", "selection", "adaptation", "fixed",
                 "forbidden", "predicates", "roles", "plays"})) {
      return;
    }
    field(value, root, "source",
          [&](const json& v, const std::string& p) { read(v, p, playbook.source); });
    field(value, root, "team_size", [&](const json& v, const std::string& p) {
      std::int32_t team_size = 0;
      read(v, p, team_size);
      playbook.team_size = team_size;
    });
    field(value, root, "scheme", [&](const json& v, const std::string& p) {
      read_enum(v, p, playbook.scheme, find_scheme, all_schemes(), "coordination scheme");
    });
    field(value, root, "default_play",
          [&](const json& v, const std::string& p) { read(v, p, playbook.default_play); });
    field(value, root, "comm_timeout",
          [&](const json& v, const std::string& p) { read(v, p, playbook.comm_timeout); });
    field(value, root, "fixed_leader",
          [&](const json& v, const std::string& p) { read(v, p, playbook.fixed_leader); });
    field(value, root, "greedy_hysteresis",
          [&](const json& v, const std::string& p) { read(v, p, playbook.greedy_hysteresis); });
    field(value, root, "selection", [&](const json& v, const std::string& p) {
      read_enum(v, p, playbook.selection, find_selection, all_selections(), "selection");
    });
    field(value, root, "adaptation",
          [&](const json& v, const std::string& p) { read(v, p, playbook.adaptation); });
    field(value, root, "fixed",
          [&](const json& v, const std::string& p) { read_array(v, p, playbook.fixed); });
    field(value, root, "forbidden",
          [&](const json& v, const std::string& p) { read_array(v, p, playbook.forbidden); });
    field(value, root, "predicates",
          [&](const json& v, const std::string& p) { read_array(v, p, playbook.predicates); });
    field(value, root, "roles",
          [&](const json& v, const std::string& p) { read_array(v, p, playbook.roles); });
    field(value, root, "plays",
          [&](const json& v, const std::string& p) { read_array(v, p, playbook.plays); });
  }

 private:
  std::vector<IrError>& errors_;
};

// Finds keys given twice in one object while nlohmann parses (it would silently keep the last),
// tracking the JSON pointer of the value being parsed.
class DuplicateKeyFinder {
 public:
  explicit DuplicateKeyFinder(std::vector<IrError>& errors) : errors_(errors) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        frames_.push_back(Frame{true, 0, {}, {}});
        break;
      case json::parse_event_t::array_start:
        frames_.push_back(Frame{false, 0, {}, {}});
        break;
      case json::parse_event_t::key: {
        Frame& frame = frames_.back();
        frame.key = parsed.get<std::string>();
        if (!frame.keys.insert(frame.key).second) {
          add_ir_error(errors_, pointer(), "key " + ticked(frame.key) + " given twice");
        }
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        next_element();
        break;
      case json::parse_event_t::value:
        next_element();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::size_t index;  // array: the element being parsed
    std::string key;    // object: the key being parsed
    std::set<std::string> keys;
  };

  void next_element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }

  std::string pointer() const {
    std::string text;
    for (const Frame& frame : frames_) {
      text += frame.object ? at("", frame.key) : at("", frame.index);
    }
    return text;
  }

  std::vector<IrError>& errors_;
  std::vector<Frame> frames_;
};

// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: …" and
// "[json.exception.out_of_range.406] number overflow parsing '1e400'" without their prefixes.
std::string json_error_text(const nlohmann::json::exception& error) {
  std::string_view what = error.what();
  if (what.starts_with("[json.exception.")) {
    const std::size_t end = what.find("] ");
    if (end != std::string_view::npos) what.remove_prefix(end + 2);
  }
  constexpr std::string_view kParseError = "parse error ";
  if (what.starts_with(kParseError)) {
    what.remove_prefix(kParseError.size());
    return "invalid JSON " + std::string(what);  // "invalid JSON at line 1, column 2: …"
  }
  return "invalid JSON: " + std::string(what);
}

}  // namespace

std::string to_json_text(const Playbook& playbook) {
  const ordered_json document = playbook;
  std::string text;
  print(text, document, 0);
  text += '\n';
  return text;
}

std::optional<Playbook> from_json_text(std::string_view text, std::vector<IrError>& errors) {
  const std::size_t errors_before = errors.size();
  try {
    std::vector<IrError> duplicates;
    json document = json::parse(text.begin(), text.end(), DuplicateKeyFinder(duplicates),
                                /*allow_exceptions=*/true, /*ignore_comments=*/false);
    for (IrError& duplicate : duplicates) {
      add_ir_error(errors, std::move(duplicate.pointer), std::move(duplicate.message));
    }
    Playbook playbook;
    Reader(errors).read_playbook(document, playbook);
    if (errors.size() != errors_before) return std::nullopt;
    return playbook;
  } catch (const nlohmann::json::exception& error) {
    add_ir_error(errors, "", json_error_text(error));
  } catch (const std::exception& error) {
    add_ir_error(errors, "", std::string("could not read the IR: ") + error.what());
  }
  return std::nullopt;
}

}  // namespace huddle::ir
