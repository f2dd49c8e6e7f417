#include "server/match_runner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iterator>
#include <stdexcept>

#include "server/coach.h"
#include "server/serve.h"

namespace huddle::server {

namespace {

using Clock = std::chrono::steady_clock;

Frame share(std::string text) { return std::make_shared<const std::string>(std::move(text)); }

// What a queued command holds beyond its Job: its client text.
std::size_t text_bytes(const protocol::Command& command) {
  if (const auto* body = std::get_if<protocol::ForcePlay>(&command.body)) return body->play.size();
  if (const auto* body = std::get_if<protocol::SetWeights>(&command.body)) {
    std::size_t bytes = 0;
    for (const auto& [name, weight] : body->weights) bytes += name.size() + sizeof weight;
    return bytes;
  }
  if (const auto* body = std::get_if<protocol::UploadPlaybook>(&command.body)) {
    return body->source.size();
  }
  return 0;
}

void send_answer(const std::weak_ptr<Subscriber>& reply_to, CoachAnswer& answer) {
  if (auto session = reply_to.lock()) {
    session->answer(share(std::move(answer.frame)), std::move(answer.refusal));
  }
}

double unix_seconds() {
  const auto since = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(since).count();
}

}  // namespace

MatchRunner::MatchRunner(std::unique_ptr<sim::match::Match> match, Hub& hub, Board& board,
                         RunnerOptions options)
    : match_(std::move(match)), hub_(hub), board_(board), options_(std::move(options)) {
  if (!(options_.speed > 0)) throw std::invalid_argument("the speed must be > 0");
  if (!(options_.rate >= kMinRate && options_.rate <= kMaxRate)) {
    throw std::invalid_argument("the state rate must be " + rate_bounds());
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
  thread_ = std::thread([this] {
    try {
      run();
    } catch (const std::exception& e) {
      // Our bug, not a client's: the match stops here, its log is completed, and the server
      // goes on serving the last state and the logs.
      std::fprintf(stderr, "huddle serve: the match stopped on an internal error: %s\n", e.what());
      try {
        match_->finish();
        if (options_.flush) options_.flush();
      } catch (const std::exception&) {
      }
    }
  });
  compiler_ = std::thread([this] { compile_uploads(); });
}

void MatchRunner::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  compile_wake_.notify_all();
  if (compiler_.joinable()) compiler_.join();
  if (thread_.joinable()) thread_.join();
  if (match_) {
    match_->finish();  // the thread is gone (or never ran): safe to touch the match here
    if (options_.flush) options_.flush();
  }
}

std::optional<protocol::Error> MatchRunner::submit(int team, protocol::Command command,
                                                   std::weak_ptr<Subscriber> reply_to) {
  if (std::holds_alternative<protocol::UploadPlaybook>(command.body)) {
    // Compiled whenever it comes, one per team at a time; the match decides when it installs it.
    std::string file_name = board_.playbook(team).second;
    {
      std::lock_guard lock(mutex_);
      bool& pending = upload_pending_.at(static_cast<std::size_t>(team));
      if (pending) {
        return protocol::Error{"busy",
                               "your team's previous playbook is still being compiled: send "
                               "the next one after its upload_result"};
      }
      pending = true;
      compiles_.push_back({team, std::move(command), std::move(file_name), std::move(reply_to)});
    }
    compile_wake_.notify_one();
    return std::nullopt;
  }
  {
    std::lock_guard lock(mutex_);
    const std::size_t bytes = sizeof(Job) + text_bytes(command);
    if (jobs_.size() >= kMaxJobs || job_bytes_ + bytes > kMaxJobBytes) {
      return protocol::Error{"busy",
                             "the match has too many commands waiting: send it again "
                             "in a moment"};
    }
    job_bytes_ += bytes;
    jobs_.push_back({team, std::move(command), std::move(reply_to), std::nullopt});
  }
  wake_.notify_all();
  return std::nullopt;
}

void MatchRunner::compile_uploads() {
  for (;;) {
    Compile job;
    {
      std::unique_lock lock(mutex_);
      compile_wake_.wait(lock, [&] { return stopping_ || !compiles_.empty(); });
      if (stopping_) return;
      job = std::move(compiles_.front());
      compiles_.pop_front();
    }
    auto& source = std::get<protocol::UploadPlaybook>(job.command.body).source;
    CompiledUpload compiled;
    try {
      compiled = compile_upload(job.file_name, source, options_.warnings);
    } catch (const std::exception& e) {
      // The compiler never throws on user input; whatever did is answered as a failed upload.
      std::fprintf(stderr, "huddle serve: internal error compiling an upload: %s\n", e.what());
      compiled = {};
    }
    std::unique_lock lock(mutex_);
    if (compiled.playbook) {
      // To the match thread, whatever the queue's bound: at most one per team.
      jobs_.push_back(
          {job.team, std::move(job.command), std::move(job.reply_to), std::move(compiled)});
      lock.unlock();
      wake_.notify_all();
      continue;
    }
    // Cleared before the answer, so that a coach answered can upload again at once.
    upload_pending_.at(static_cast<std::size_t>(job.team)) = false;
    lock.unlock();
    CoachAnswer answer = failed_upload(job.command.id, compiled);
    send_answer(job.reply_to, answer);
  }
}

void MatchRunner::execute(Job& job) {
  CoachAnswer answer;
  if (job.compiled) {
    auto& source = std::get<protocol::UploadPlaybook>(job.command.body).source;
    answer = install_upload(*match_, job.team, job.command.id, *job.compiled, std::move(source));
    std::lock_guard lock(mutex_);
    upload_pending_.at(static_cast<std::size_t>(job.team)) = false;
  } else {
    answer = execute_coach_command(*match_, job.team, job.command);
  }
  if (answer.strategy_changed) publish_info(true);
  if (answer.source) {
    board_.set_playbook(job.team, std::move(*answer.source), match_->playbook(job.team).source);
  }
  send_answer(job.reply_to, answer);
  publish_allowed(false);
}

void MatchRunner::publish_info(bool announce) {
  const std::string info = protocol::match_info_json(*match_, options_.rate);
  // Set before the broadcast: a session joins the hub before it reads the info for its hello,
  // so every client gets the new description one way or the other. Announced before the
  // coach's answer goes out, so a viewer has the new plays and regions when it reads the answer.
  board_.set_match_info(info);
  if (announce) hub_.broadcast(share(protocol::match_update(info)), FrameKind::Message);
}

void MatchRunner::publish_allowed(bool force) {
  std::array<std::vector<std::string>, 3> allowed;
  allowed[0] = protocol::allowed_commands({-1}, nullptr);
  for (int team = 0; team < 2; ++team) {
    const sim::match::CoachPermissions permissions = match_->coach_permissions(team);
    // A team without robots has no playbook to ask, and may change nothing anyway.
    const bool adapts = permissions.change_strategy && match_->playbook(team).adaptation.enabled;
    allowed[static_cast<std::size_t>(team + 1)] =
        protocol::allowed_commands({team}, &permissions, adapts);
  }
  if (!force && allowed == allowed_) return;
  allowed_ = allowed;
  board_.set_allowed(allowed);
  if (force) return;
  const std::string phase = protocol::phase_name(match_->game_state().phase);
  std::array<Frame, 3> frames;
  for (std::size_t i = 0; i < 3; ++i) frames[i] = share(protocol::allowed(allowed[i], phase));
  hub_.broadcast_by_role(frames);
}

void MatchRunner::publish_events() {
  // One message for the tick, however many events it had: each broadcast is a write to every
  // viewer, and a kickoff or a forced play changes every robot's role in the same tick.
  std::span<const sim::match::EventRecord> events = match_->recent_events();
  // A refused coach call is the log's and its coach's business (its error), not every
  // viewer's: a flood of them would otherwise be a flood to everyone.
  const auto refused = [](const sim::match::EventRecord& e) {
    const auto* call = e.as<sim::match::event::Coach>();
    return call != nullptr && !call->accepted;
  };
  std::vector<sim::match::EventRecord> kept;
  if (std::any_of(events.begin(), events.end(), refused)) {
    std::copy_if(events.begin(), events.end(), std::back_inserter(kept),
                 [&](const sim::match::EventRecord& e) { return !refused(e); });
    events = kept;
  }
  if (events.empty()) return;
  hub_.broadcast(share(protocol::events(events)), FrameKind::Message);
}

void MatchRunner::publish_state() {
  Frame frame = share(protocol::state(++seq_, match_->state(), unix_seconds()));
  board_.set_latest_state(frame);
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
      job_bytes_ = 0;
    }
    for (Job& job : jobs) execute(job);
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
