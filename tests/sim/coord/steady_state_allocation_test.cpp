// step() runs for 8 agents every 10 ms of a 20-minute match, about a million calls: in steady
// state it must not touch the heap. This executable replaces the global operator new to count
// allocations made while coordinators step, through play changes, team changes, broadcasts and
// fallbacks, under each scheme.
// This file replaces the global operator new/delete to count allocations. GCC 12 at -O2 inlines
// the replacements into library code and takes the malloc/free pair behind them for a
// mismatched new/delete; they are a matched pair by construction.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include "sim/coord/coordinator.h"
#include "tests/sim/coord/coord_test_support.h"

namespace {

bool counting = false;
std::size_t allocations = 0;

}  // namespace

void* operator new(std::size_t size) {
  if (counting) ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace huddle::sim::coord {
namespace {

// Robot 1 (or 2) of a four-robot team, its teammates all heard, its inputs prepared up front so
// that nothing but the coordinator can allocate inside the counted window.
std::size_t allocations_while_stepping(const ir::Playbook& playbook, int self) {
  auto coordinator = Coordinator::make(playbook, self);
  ir::PredicateEvaluator evaluator(playbook);
  const std::vector<double> reported(playbook.roles.size(), 0.5);
  std::vector<TeammateView> views;
  for (int r = 1; r <= 4; ++r) {
    if (r == self) continue;
    views.push_back({r, 0, {}, reported});
    views.back().features.position = {-2.0 + r, 0.5};
    views.back().features.time_to_ball = 1.0 + r;
  }
  const std::vector<int> everyone{1, 2, 3, 4}, short_handed{1, 2, 4};
  PlayBroadcast broadcast;
  broadcast.leader = 1;
  broadcast.play = 0;
  broadcast.role_of_robot.fill(-1);
  for (int r = 0; r < 4; ++r) broadcast.role_of_robot[static_cast<std::size_t>(r)] = 0;
  std::vector<PlayBroadcast> inbox(1, broadcast);

  CoordinationInput input;
  input.team.field_length = 6;
  input.teammates = views;
  std::size_t counted = 0;
  for (int tick = 0; tick < 3000; ++tick) {
    const double now = tick * testing::kTick;
    input.now = now;
    // Every second a goal flips the legged play; every 1.5 s a penalty starts or ends; for a
    // stretch nobody is heard (fallback); the ball wobbles under the greedy attacker.
    input.team.our_score = (tick / 100) % 2;
    input.team.possession = static_cast<ir::PossessionValue>((tick / 70) % 3);
    input.active =
        (tick / 150) % 2 == 0 ? std::span<const int>(everyone) : std::span<const int>(short_handed);
    const bool outage = tick > 2000 && tick < 2300;
    for (auto& view : views) {
      if (!outage) view.last_heard = now;
      view.features.time_to_ball = 2.0 + 0.1 * ((tick + view.number) % 3);
    }
    inbox[0].sent_at = now;
    inbox[0].play = static_cast<std::int32_t>((tick / 100) % 2);
    input.broadcasts =
        outage ? std::span<const PlayBroadcast>() : std::span<const PlayBroadcast>(inbox);
    evaluator.update(input.team, now);
    counting = tick >= 10;  // the first steps may size what they keep
    const std::size_t before = allocations;
    const CoordinationOutput out = coordinator->step(input, evaluator);
    counted += allocations - before;
    counting = false;
    if (out.play < 0) ADD_FAILURE() << "no play at tick " << tick;
  }
  return counted;
}

TEST(SteadyStateAllocationTest, PlayBasedLeaderAndFollowerNeverAllocate) {
  const ir::Playbook playbook = testing::legged();
  EXPECT_EQ(allocations_while_stepping(playbook, 1), 0U);
  EXPECT_EQ(allocations_while_stepping(playbook, 2), 0U);
}

TEST(SteadyStateAllocationTest, UtilityBasedNeverAllocates) {
  EXPECT_EQ(allocations_while_stepping(testing::clockwork_orange(true), 2), 0U);
}

TEST(SteadyStateAllocationTest, GreedyNeverAllocates) {
  ir::Playbook playbook = testing::legged(ir::Scheme::Greedy);
  // legged() has no Attacker or Supporter; reuse its Striker and Independent under those names.
  playbook.roles[3].name = "Attacker";
  playbook.roles[4].name = "Supporter";
  EXPECT_EQ(allocations_while_stepping(playbook, 2), 0U);
}

TEST(SteadyStateAllocationTest, TheCounterSeesAllocations) {
  // Without this the tests above could pass with a counter that never counts.
  counting = true;
  const std::size_t before = allocations;
  auto* p = new std::vector<int>(100);
  counting = false;
  EXPECT_GT(allocations, before);
  delete p;
}

}  // namespace
}  // namespace huddle::sim::coord
