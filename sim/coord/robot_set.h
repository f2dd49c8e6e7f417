// A set of robot numbers of one team (1..kMaxRobots) as one machine word: the coordinator builds
// several every tick (on the field, heard from, assignable), so they must cost nothing to make,
// copy and compare, and never allocate.
#pragma once

#include <bit>
#include <cstdint>
#include <span>

#include "ir/ir.h"

namespace huddle::sim::coord {

// The largest team the IR describes; robot numbers run 1..kMaxRobots.
inline constexpr int kMaxRobots = ir::kMaxTeamSize;

class RobotSet {
 public:
  constexpr RobotSet() = default;

  // The numbers of `numbers` that lie in 1..team_size; others (and repeats) are ignored, so a
  // garbled list from a caller cannot make a robot count twice.
  static RobotSet of(std::span<const int> numbers, int team_size) {
    RobotSet set;
    for (int number : numbers) {
      if (number >= 1 && number <= team_size && number <= kMaxRobots) set.insert(number);
    }
    return set;
  }

  // Robots 1..team_size.
  static RobotSet team(int team_size) {
    RobotSet set;
    for (int number = 1; number <= team_size && number <= kMaxRobots; ++number) set.insert(number);
    return set;
  }

  constexpr bool contains(int number) const {
    return number >= 1 && number <= kMaxRobots && (bits_ & bit(number)) != 0;
  }
  // `number` must lie in 1..kMaxRobots.
  constexpr void insert(int number) { bits_ |= bit(number); }
  constexpr void erase(int number) {
    if (number >= 1 && number <= kMaxRobots) bits_ &= ~bit(number);
  }

  constexpr bool empty() const { return bits_ == 0; }
  constexpr int size() const { return std::popcount(bits_); }
  // The lowest number in the set; -1 when it is empty.
  constexpr int lowest() const { return bits_ == 0 ? -1 : std::countr_zero(bits_) + 1; }
  // How many members have a lower number than `number`: its rank in ascending order.
  constexpr int rank(int number) const { return std::popcount(bits_ & (bit(number) - 1)); }

  constexpr RobotSet operator&(RobotSet other) const { return RobotSet(bits_ & other.bits_); }
  constexpr RobotSet operator|(RobotSet other) const { return RobotSet(bits_ | other.bits_); }
  // The members of this set that are not in `other`.
  constexpr RobotSet operator-(RobotSet other) const { return RobotSet(bits_ & ~other.bits_); }
  friend constexpr bool operator==(RobotSet, RobotSet) = default;

  // Members in ascending order: `for (int number : set)`.
  class Iterator {
   public:
    constexpr explicit Iterator(std::uint32_t bits) : bits_(bits) {}
    constexpr int operator*() const { return std::countr_zero(bits_) + 1; }
    constexpr Iterator& operator++() {
      bits_ &= bits_ - 1;
      return *this;
    }
    friend constexpr bool operator==(Iterator, Iterator) = default;

   private:
    std::uint32_t bits_;
  };
  constexpr Iterator begin() const { return Iterator(bits_); }
  constexpr Iterator end() const { return Iterator(0); }

 private:
  constexpr explicit RobotSet(std::uint32_t bits) : bits_(bits) {}
  static constexpr std::uint32_t bit(int number) { return std::uint32_t{1} << (number - 1); }

  std::uint32_t bits_ = 0;  // bit n-1 for robot n
};

}  // namespace huddle::sim::coord
