#include "sim/coord/allocation.h"

#include <cmath>
#include <cstddef>
#include <limits>

namespace huddle::sim::coord {
namespace {

constexpr double kWorst = -std::numeric_limits<double>::infinity();

double sane(double utility) { return std::isnan(utility) ? kWorst : utility; }

// The unassigned robot of highest utility for slot `s` among those `eligible` accepts, ties to the
// lower index; -1 when none is eligible. The first eligible robot is the starting best, so a
// robot of utility -infinity still gets a role when nobody better is left.
template <class Eligible>
int best_robot(std::size_t s, std::span<const double> utilities,
               std::span<const std::int32_t> assigned, Eligible eligible) {
  const std::size_t n = assigned.size();
  int best = -1;
  double best_utility = kWorst;
  for (std::size_t i = 0; i < n; ++i) {
    if (assigned[i] >= 0 || !eligible(i)) continue;
    const double utility = sane(utilities[s * n + i]);
    if (best < 0 || utility > best_utility) {
      best = static_cast<int>(i);
      best_utility = utility;
    }
  }
  return best;
}

}  // namespace

void allocate(std::span<const std::int32_t> roles, std::span<const std::int32_t> previous,
              std::span<const double> utilities, std::span<std::int32_t> assigned) {
  for (std::int32_t& role : assigned) role = -1;
  // A team has at most kMaxRobots robots, so no slot past that can ever be filled.
  const std::size_t slots = roles.size() < kMaxRobots ? roles.size() : kMaxRobots;
  bool filled[kMaxRobots] = {};

  for (std::size_t s = 0; s < slots; ++s) {
    const std::int32_t role = roles[s];
    const int keeper =
        best_robot(s, utilities, assigned, [&](std::size_t i) { return previous[i] == role; });
    if (keeper >= 0) {
      assigned[static_cast<std::size_t>(keeper)] = role;
      filled[s] = true;
    }
  }
  for (std::size_t s = 0; s < slots; ++s) {
    if (filled[s]) continue;
    const int robot = best_robot(s, utilities, assigned, [](std::size_t) { return true; });
    if (robot < 0) break;  // every robot has a role: the remaining slots go unfilled
    assigned[static_cast<std::size_t>(robot)] = roles[s];
  }
}

std::int32_t rule_role(const ir::Play& play, RobotSet assignable_active, int robot) {
  if (!assignable_active.contains(robot)) return -1;
  const auto k = static_cast<std::size_t>(assignable_active.size());
  if (k == 0 || k > play.roles_for_count.size()) return -1;
  return play.roles_for_count[k - 1][static_cast<std::size_t>(assignable_active.rank(robot))];
}

}  // namespace huddle::sim::coord
