#include "compiler/sema/semantic_model.h"

namespace huddle::sema {
namespace {

std::int32_t find_in(const std::unordered_map<std::string_view, std::int32_t>& index,
                     std::string_view name) {
  const auto found = index.find(name);
  return found == index.end() ? -1 : found->second;
}

}  // namespace

std::string_view describe(Type type) {
  switch (type) {
    case Type::Number:
      return "a number";
    case Type::Boolean:
      return "a boolean";
    case Type::Possession:
      return "a possession";
    case Type::Point:
      return "a point";
    case Type::Error:
      break;
  }
  return "an invalid expression";
}

ir::ValueType value_type(Type type) {
  switch (type) {
    case Type::Number:
      return ir::ValueType::Number;
    case Type::Boolean:
      return ir::ValueType::Boolean;
    case Type::Possession:
      return ir::ValueType::Possession;
    case Type::Point:
      return ir::ValueType::Point;
    case Type::Error:
      break;
  }
  return ir::ValueType::Number;
}

std::int32_t Scope::find_predicate(std::string_view name) const {
  return find_in(predicate_index, name);
}
std::int32_t Scope::find_role(std::string_view name) const { return find_in(role_index, name); }
std::int32_t Scope::find_play(std::string_view name) const { return find_in(play_index, name); }

}  // namespace huddle::sema
