// The plays' weights as the play selector reads them: at first the playbook's WEIGHT lines (or
// the weights a team carried over from its last match), then what ADAPT learns from outcomes
// and what the coach sets (McMillen & Veloso's future work, after Bowling, Browning & Veloso:
// selection by weight, weights updated multiplicatively from a play's outcome). Every robot keeps
// its own copy: the leader updates its copy and broadcasts it with the play; a follower takes the
// leader's, so that whoever leads next continues from the weights it last heard.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "ir/ir.h"

namespace huddle::sim::coord {

// The playbook's WEIGHT lines, one per play in playbook order: where the weights start, and
// what the coach's reset goes back to.
std::vector<double> declared_weights(const ir::Playbook& playbook);

class PlayWeights {
 public:
  // The playbook's WEIGHT lines, version 0, not frozen.
  explicit PlayWeights(const ir::Playbook& playbook);

  std::span<const double> values() const { return values_; }
  // How many times they changed since the match began (updates and the coach's calls), across
  // leaders: the newest weights win (adopt).
  std::uint32_t version() const { return version_; }
  bool frozen() const { return frozen_; }

  // ADAPT's update for an outcome of `reward` while `play` runs, `drawn_with` the probabilities
  // of the draw that chose it (Selection::probabilities; empty when it was not drawn, as if it
  // had been with probability 1): ir::UpdateRule's factors on the weights, then every weight
  // rescaled so that their sum is what it was, those that would leave the bounds held at them
  // and the others rescaled to make up the sum. Does nothing and returns false when
  // `adaptation` is not enabled or the weights are frozen.
  bool update(const ir::Adaptation& adaptation, std::int32_t play, double reward,
              std::span<const double> drawn_with);

  // The coach's weights, or the ones carried over from another match: one per play. A new
  // version.
  void set(std::span<const double> weights);
  // The coach's freeze: while frozen, update() changes nothing.
  void freeze(bool frozen) { frozen_ = frozen; }

  // A follower's copy of the weights a broadcast carries, `version` theirs: taken when at least
  // as new as its own (the leader's broadcasts are the only newer source).
  void adopt(std::span<const double> weights, std::uint32_t version);

 private:
  // The weights rescaled to `sum`, within the adaptation's bounds (as far as the bounds allow).
  void keep_sum_within_bounds(const ir::Adaptation& adaptation, double sum);

  std::vector<double> values_;  // one per play, in playbook order
  std::uint32_t version_ = 0;
  bool frozen_ = false;
};

}  // namespace huddle::sim::coord
