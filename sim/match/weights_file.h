// A team's learnt weights as a file, to carry ADAPT's learning from one match to the next
// (`huddle run --home-weights FILE`, an experiment's league): a small JSON document that names
// each play, so a file still reads after plays are added to or reordered in the playbook.
//
//   {"huddle_weights":1,"playbook":"adaptation.play","matches":3,
//    "weights":{"Attack":2.0137,"Defend":0.61,"Balanced":1}}
//
// `matches`: how many matches the weights were learnt over.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ir/ir.h"

namespace huddle::sim::match {

inline constexpr int kWeightsFileVersion = 1;

struct LearntWeights {
  std::vector<double> weights;  // one per play of the playbook, in its order
  int matches = 0;
};

// The file's text for `learnt` (weights one per play of `playbook`), ending in a newline.
std::string weights_file_text(const ir::Playbook& playbook, const LearntWeights& learnt);

// Reads a weights file for `playbook` (which must ADAPT): every play it names must be one of the
// playbook's and lie within its BOUNDS; a play it does not name starts from its WEIGHT line.
// nullopt with `error` saying what is wrong and where (a key, a play) otherwise.
std::optional<LearntWeights> read_weights_file(std::string_view text, const ir::Playbook& playbook,
                                               std::string& error);

}  // namespace huddle::sim::match
