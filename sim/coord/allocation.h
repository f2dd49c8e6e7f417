// Role allocation, the part both papers share: roles in priority order, each to the remaining
// robot of highest utility (Spaan, Vlassis & Groen §3.1), optionally after keeping every robot
// whose role is still wanted (McMillen & Veloso §3.4, role preservation). And the pre-agreed rule
// a robot that has lost the leader derives its role by (McMillen & Veloso §3.2). Pure functions
// over small fixed-size data: no allocation, no strings.
#pragma once

#include <cstdint>
#include <span>

#include "ir/ir.h"
#include "sim/coord/robot_set.h"

namespace huddle::sim::coord {

// Assigns the roles `roles` (role indices, most important first) to robots 0..n-1, where
// n = previous.size() = assigned.size() and the robots are listed in ascending robot number, so
// that "ties to the lower number" is "ties to the lower index". `utilities` is row-major, one row
// per slot: utilities[s * n + i] is robot i's utility for roles[s] (a NaN counts as -infinity).
// `previous[i]` is the role robot i held before, -1 for none.
//
//  1. Preservation. For each slot in priority order whose role some still unassigned robot held
//     before, the holder of highest utility for it (ties: lower number) keeps it. So every robot
//     whose role appears in `roles` keeps it, as far as the role's multiplicity allows: with
//     three former InterceptBall robots and two InterceptBall slots, the two best keep theirs.
//  2. Greedy. Each remaining slot in priority order goes to the unassigned robot of highest
//     utility for it, ties to the lower number.
//
// Pass every `previous` as -1 for Spaan et al.'s F, which has no preservation step. With fewer
// roles than robots the last robots get -1; with more roles than robots the least important roles
// go unfilled. `assigned[i]` receives robot i's role or -1.
void allocate(std::span<const std::int32_t> roles, std::span<const std::int32_t> previous,
              std::span<const double> utilities, std::span<std::int32_t> assigned);

// The rule the whole team knows in advance (McMillen & Veloso §3.2: "a predefined agreement
// among the team members"), used by a robot that has heard no play broadcast within COMM_TIMEOUT:
// the active assignable robots (those on the field, FIXED robots left out) in ascending number;
// the robot of rank r takes roles_for_count[k-1][r] of `play`, where k is their count. Every robot
// that applies it to the same game-controller list derives the same assignment without a single
// message. -1 when `robot` is not in `assignable_active` or the set is empty.
std::int32_t rule_role(const ir::Play& play, RobotSet assignable_active, int robot);

}  // namespace huddle::sim::coord
