#include "server/match_runner.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "server/coach.h"

namespace huddle::server {

namespace {

using Clock = std::chrono::steady_clock;

Frame share(std::string text) { return std::make_shared<const std::string>(std::move(text)); }

double unix_seconds() {
  const auto since = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(since).count();
}

}  // namespace

MatchRunner::MatchRunner(std::unique_ptr<sim::match::Match> match, Hub& hub, RunnerOptions options)
    : match_(std::move(match)), hub_(hub), options_(std::move(options)) {
  if (!(options_.speed > 0)) throw std::invalid_argument("the speed must be > 0");
  if (!(options_.rate >= 1 && options_.rate <= 60)) {
    throw std::invalid_argument("the state rate must be 1..60 Hz");
  }
  // Published before the first client can connect: the description, what each role may do, a
  // first state frame.
  publish_info(false);
  publish_allowed(true);
  publish_state();
}

MatchRunner::~MatchRunner() { stop(); }

void MatchRunner::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] { run(); });
}

void MatchRunner::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (match_) {
    match_->finish();  // the thread is gone (or never ran): safe to touch the match here
    if (options_.flush) options_.flush();
  }
}

void MatchRunner::submit(int team, protocol::Command command, std::weak_ptr<Subscriber> reply_to) {
  {
    std::lock_guard lock(mutex_);
    jobs_.push_back({team, std::move(command), std::move(reply_to)});
  }
  wake_.notify_all();
}

void MatchRunner::publish_info(bool announce) {
  const std::string info = protocol::match_info_json(*match_, options_.rate);
  // Set before the broadcast: a session joins the hub before it reads the info for its hello,
  // so every client gets the new description one way or the other. Announced before the
  // coach's answer goes out, so a viewer has the new plays and regions when it reads the answer.
  hub_.set_match_info(info);
  if (announce) hub_.broadcast(share(protocol::match_update(info)), FrameKind::Message);
}

void MatchRunner::publish_allowed(bool force) {
  std::array<std::vector<std::string>, 3> allowed;
  allowed[0] = protocol::allowed_commands({-1}, nullptr);
  for (int team = 0; team < 2; ++team) {
    const sim::match::CoachPermissions permissions = match_->coach_permissions(team);
    allowed[static_cast<std::size_t>(team + 1)] = protocol::allowed_commands({team}, &permissions);
  }
  if (!force && allowed == allowed_) return;
  allowed_ = allowed;
  hub_.set_allowed(allowed);
  if (force) return;
  const std::string phase = protocol::phase_name(match_->game_state().phase);
  std::array<Frame, 3> frames;
  for (std::size_t i = 0; i < 3; ++i) frames[i] = share(protocol::allowed(allowed[i], phase));
  hub_.broadcast_by_role(frames);
}

void MatchRunner::publish_events() {
  // One message for the tick, however many events it had: each broadcast is a write to every
  // viewer, and a kickoff or a forced play changes every robot's role in the same tick.
  const std::span<const sim::match::LogEvent> events = match_->recent_events();
  if (events.empty()) return;
  hub_.broadcast(share(protocol::events(events)), FrameKind::Message);
}

void MatchRunner::publish_state() {
  const sim::match::MatchSnapshot snapshot = match_->snapshot();
  std::array<protocol::TeamExtra, 2> extra;
  for (std::size_t t = 0; t < 2; ++t) {
    if (snapshot.network[t].delivered != last_delivered_[t]) {
      last_delivered_[t] = snapshot.network[t].delivered;
      last_delivery_time_[t] = snapshot.time;
    }
    extra[t].since_last_delivery = snapshot.time - last_delivery_time_[t];
  }
  Frame frame = share(protocol::state(++seq_, snapshot, extra, unix_seconds()));
  hub_.set_latest_state(frame);
  hub_.broadcast(frame, FrameKind::State);
  frames_.fetch_add(1, std::memory_order_relaxed);
}

void MatchRunner::run() {
  const auto tick_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(match_->profile().step_seconds / options_.speed));
  const auto frame_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.rate));
  const auto max_backlog = std::chrono::milliseconds(500);
  auto next_tick = Clock::now();
  auto next_frame = next_tick + frame_period;
  auto next_flush = next_tick + std::chrono::seconds(1);
  bool end_written = false;
  for (;;) {
    std::deque<Job> jobs;
    {
      std::unique_lock lock(mutex_);
      const auto until = match_->finished() ? next_frame : std::min(next_tick, next_frame);
      wake_.wait_until(lock, until, [&] { return stopping_ || !jobs_.empty(); });
      if (stopping_) break;
      jobs.swap(jobs_);
    }
    for (Job& job : jobs) {
      CoachAnswer answer = execute_coach_command(*match_, job.team, job.command);
      if (answer.strategy_changed) publish_info(true);
      if (answer.source) {
        hub_.set_playbook(job.team, std::move(*answer.source), match_->playbook(job.team).source);
      }
      if (auto session = job.reply_to.lock()) {
        session->send(share(std::move(answer.frame)), FrameKind::Message);
      }
      publish_allowed(false);
    }
    // Ticks that are due, without starving the frames when the simulation falls behind.
    while (!match_->finished() && Clock::now() >= next_tick) {
      match_->tick();
      ticks_.fetch_add(1, std::memory_order_relaxed);
      next_tick += tick_period;
      publish_events();
      publish_allowed(false);
      if (Clock::now() >= next_frame) break;
    }
    const auto now = Clock::now();
    if (now - next_tick > max_backlog) next_tick = now;
    if (match_->finished() && !end_written) {
      match_->finish();
      end_written = true;
      if (options_.flush) options_.flush();
    }
    if (now >= next_frame) {
      publish_state();
      next_frame += frame_period;
      if (now >= next_frame) next_frame = now + frame_period;
    }
    if (now >= next_flush) {
      if (options_.flush) options_.flush();
      next_flush = now + std::chrono::seconds(1);
    }
  }
}

}  // namespace huddle::server
