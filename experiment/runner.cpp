#include "experiment/runner.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "compiler/diag/source.h"
#include "experiment/outputs.h"
#include "experiment/trial.h"
#include "experiment/trial_json.h"

namespace huddle::experiment {

namespace {

namespace fs = std::filesystem;

using Item = std::int64_t;  // configuration x trials + index

std::string path_in(const std::string& dir, const char* file) {
  return (fs::path(dir) / file).string();
}

// The trials of a folder, by item; `error` on a folder that is not this experiment's.
struct FolderTrials {
  std::map<Item, TrialResult> trials;
  std::string error;
};

// Reads DIR/trials.jsonl: every whole line; a torn last line (a write cut short) is dropped and
// cut off the file, so that appending goes on after the last whole trial.
FolderTrials read_folder_trials(const std::string& dir, const ExperimentInfo& info) {
  FolderTrials out;
  const std::string path = path_in(dir, kTrialsFile);
  if (!fs::exists(path)) return out;
  std::string error;
  const auto text = diag::read_file(path, error);
  if (!text) {
    out.error = "cannot read " + path + ": " + error;
    return out;
  }
  std::map<std::string, std::size_t> configuration_index;
  for (std::size_t c = 0; c < info.configurations.size(); ++c) {
    configuration_index.emplace(info.configurations[c].name, c);
  }
  std::size_t start = 0;
  int line_number = 0;
  while (start < text->size()) {
    const std::size_t end = text->find('\n', start);
    ++line_number;
    if (end == std::string::npos) {
      // Torn: the run stopped in the middle of writing this line.
      fs::resize_file(path, start);
      break;
    }
    const std::string_view line(text->data() + start, end - start);
    start = end + 1;
    auto trial = read_trial_line(line, error);
    const auto c =
        trial ? configuration_index.find(trial->configuration) : configuration_index.end();
    if (!trial || c == configuration_index.end() || trial->index < 0 ||
        trial->index >= info.trials) {
      out.error = path + ":" + std::to_string(line_number) + ": not a trial of this experiment" +
                  (trial ? "" : ": " + error);
      return out;
    }
    const Item item = static_cast<Item>(c->second) * info.trials + trial->index;
    out.trials.insert_or_assign(item, std::move(*trial));
  }
  return out;
}

// Creates the folder and its experiment.json, or checks that the one there is this experiment.
std::string prepare_folder(const std::string& dir, const ExperimentInfo& info,
                           const std::string& fingerprint) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create " + dir + ": " + ec.message();
  const std::string path = path_in(dir, kExperimentFile);
  std::string error;
  if (fs::exists(path)) {
    const auto text = diag::read_file(path, error);
    if (!text) return "cannot read " + path + ": " + error;
    const auto record = read_experiment_json(*text, error);
    if (!record) return path + " is not an experiment's record: " + error;
    if (record->fingerprint != fingerprint) {
      return dir + " holds the results of another experiment (`" + record->info.name +
             "`, or this one before its file or playbooks changed): choose another --out, or "
             "remove the folder to start again";
    }
    return "";
  }
  if (!diag::write_file_atomically(path, experiment_json(info, fingerprint), error)) {
    return "cannot write " + path + ": " + error;
  }
  return "";
}

// Appends lines to trials.jsonl, each with one write(2), so a line is whole or torn at its end.
class TrialAppender {
 public:
  explicit TrialAppender(const std::string& path)
      : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644)) {
    if (fd_ < 0) error_ = std::strerror(errno);
  }
  ~TrialAppender() {
    if (fd_ >= 0) ::close(fd_);
  }
  TrialAppender(const TrialAppender&) = delete;
  TrialAppender& operator=(const TrialAppender&) = delete;

  const std::string& error() const { return error_; }
  bool append(const TrialResult& trial) {
    const std::string line = trial_json_line(trial) + "\n";
    std::size_t written = 0;
    while (written < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = std::strerror(errno);
        return false;
      }
      written += static_cast<std::size_t>(n);
    }
    return true;
  }

 private:
  int fd_;
  std::string error_;
};

// When the folder holds every trial: trials.jsonl in item order, and the summary's files.
std::string finish_folder(const std::string& dir, const ExperimentInfo& info,
                          const std::map<Item, TrialResult>& trials) {
  std::string text;
  std::vector<TrialResult> ordered;
  ordered.reserve(trials.size());
  for (const auto& [item, trial] : trials) {
    text += trial_json_line(trial) + "\n";
    ordered.push_back(trial);
  }
  std::string error;
  const std::string path = path_in(dir, kTrialsFile);
  if (!diag::write_file_atomically(path, text, error)) return "cannot write " + path + ": " + error;
  return write_outputs(dir, info, ordered);
}

Item total_items(const ExperimentInfo& info) {
  return static_cast<Item>(info.configurations.size()) * info.trials;
}

}  // namespace

std::optional<Shard> parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  auto whole = [](std::string_view s) -> std::optional<int> {
    if (s.empty() || s.size() > 6) return std::nullopt;
    int v = 0;
    for (char c : s) {
      if (c < '0' || c > '9') return std::nullopt;
      v = v * 10 + (c - '0');
    }
    return v;
  };
  const auto index = whole(text.substr(0, slash));
  const auto count = whole(text.substr(slash + 1));
  if (!index || !count || *count < 1 || *index >= *count) return std::nullopt;
  return Shard{*index, *count};
}

RunReport run_experiment(const ExperimentSpec& spec, const RunOptions& options) {
  RunReport report;
  const ExperimentInfo& info = spec.info;
  if (std::string error = prepare_folder(options.out_dir, info, experiment_fingerprint(spec));
      !error.empty()) {
    report.error = error;
    return report;
  }
  FolderTrials existing = read_folder_trials(options.out_dir, info);
  if (!existing.error.empty()) {
    report.error = existing.error;
    return report;
  }
  std::map<Item, TrialResult> trials = std::move(existing.trials);

  std::vector<Item> work;
  int shard_total = 0;
  for (Item item = options.shard.index; item < total_items(info); item += options.shard.count) {
    ++shard_total;
    if (trials.find(item) == trials.end()) work.push_back(item);
  }
  report.shard_total = shard_total;
  report.resumed = shard_total - static_cast<int>(work.size());

  TrialAppender appender(path_in(options.out_dir, kTrialsFile));
  if (!appender.error().empty()) {
    report.error =
        "cannot write " + path_in(options.out_dir, kTrialsFile) + ": " + appender.error();
    return report;
  }

  const auto started = std::chrono::steady_clock::now();
  std::mutex mutex;  // guards everything below it, the appender and the progress callback
  std::size_t next = 0;
  Progress progress;
  progress.total = shard_total;
  progress.done = report.resumed;
  progress.resumed = report.resumed;
  std::string failure;
  if (options.on_progress) options.on_progress(progress);

  auto stopping = [&] { return options.stop && options.stop->load(); };
  auto worker = [&] {
    for (;;) {
      Item item = 0;
      {
        std::lock_guard lock(mutex);
        if (next >= work.size() || !failure.empty() || stopping()) return;
        item = work[next++];
      }
      const auto c = static_cast<std::size_t>(item / info.trials);
      const int index = static_cast<int>(item % info.trials);
      std::optional<TrialResult> result;
      std::string error;
      try {
        result = run_trial(spec, c, index, options.stop);
      } catch (const std::exception& e) {
        error = "trial " + std::to_string(index) + " of `" + info.configurations[c].name +
                "` cannot be played: " + e.what();
      }
      std::lock_guard lock(mutex);
      if (!error.empty()) {
        if (failure.empty()) failure = error;
        return;
      }
      if (!result) return;  // abandoned: stopping
      if (!appender.append(*result)) {
        if (failure.empty()) failure = "cannot append to trials.jsonl: " + appender.error();
        return;
      }
      ++report.played;
      ++progress.done;
      progress.elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      auto& stored = trials.insert_or_assign(item, std::move(*result)).first->second;
      progress.last = &stored;
      if (options.on_progress) options.on_progress(progress);
    }
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(work.size())));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();

  if (!failure.empty()) {
    report.error = failure;
    return report;
  }
  report.interrupted = report.resumed + report.played < shard_total;
  report.complete = static_cast<Item>(trials.size()) == total_items(info);
  if (report.complete) {
    if (std::string error = finish_folder(options.out_dir, info, trials); !error.empty()) {
      report.error = error;
      return report;
    }
  }
  report.ok = true;
  return report;
}

MergeReport merge_folders(const std::vector<std::string>& folders, const std::string& out_dir) {
  MergeReport report;
  std::optional<ExperimentRecord> first;
  std::map<Item, TrialResult> trials;
  std::string error;
  for (const std::string& dir : folders) {
    const std::string path = path_in(dir, kExperimentFile);
    const auto text = diag::read_file(path, error);
    if (!text) {
      report.error = "cannot read " + path + ": " + error + " (is " + dir +
                     " the output folder of `huddle experiment`?)";
      return report;
    }
    auto record = read_experiment_json(*text, error);
    if (!record) {
      report.error = path + " is not an experiment's record: " + error;
      return report;
    }
    if (first && record->fingerprint != first->fingerprint) {
      report.error = dir + " holds another experiment than " + folders.front() +
                     " (their experiment.json differ): only shards of one experiment merge";
      return report;
    }
    if (!first) first = std::move(record);
    FolderTrials found = read_folder_trials(dir, first->info);
    if (!found.error.empty()) {
      report.error = found.error;
      return report;
    }
    for (auto& [item, trial] : found.trials) {
      auto [it, inserted] = trials.emplace(item, trial);
      if (!inserted && trial_json_line(it->second) != trial_json_line(trial)) {
        report.error = "trial " + std::to_string(trial.index) + " of `" + trial.configuration +
                       "` differs between the folders: they were run by different builds?";
        return report;
      }
    }
  }
  if (!first) {
    report.error = "no folder to merge";
    return report;
  }
  const ExperimentInfo& info = first->info;
  if (std::string e = prepare_folder(out_dir, info, first->fingerprint); !e.empty()) {
    report.error = e;
    return report;
  }
  // What the output folder already holds counts too (a merge into a shard's own folder).
  FolderTrials there = read_folder_trials(out_dir, info);
  for (auto& [item, trial] : there.trials) trials.emplace(item, std::move(trial));
  report.trials = static_cast<int>(trials.size());
  report.expected = static_cast<int>(total_items(info));
  report.complete = static_cast<Item>(trials.size()) == total_items(info);
  if (report.complete) {
    if (std::string e = finish_folder(out_dir, info, trials); !e.empty()) {
      report.error = e;
      return report;
    }
  } else {
    std::string text;
    for (const auto& [item, trial] : trials) text += trial_json_line(trial) + "\n";
    const std::string path = path_in(out_dir, kTrialsFile);
    if (!diag::write_file_atomically(path, text, error)) {
      report.error = "cannot write " + path + ": " + error;
      return report;
    }
  }
  report.ok = true;
  return report;
}

}  // namespace huddle::experiment
