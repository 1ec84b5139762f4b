#include "console/job_state.h"

#include <array>
#include <utility>

namespace cloudrp::console {
namespace {

constexpr std::array<std::pair<JobState, const char*>, 9> kStates{{
    {JobState::slicing, "slicing"},     {JobState::ready, "ready"},
    {JobState::queued, "queued"},       {JobState::building, "building"},
    {JobState::paused, "paused"},       {JobState::completed, "completed"},
    {JobState::aborted, "aborted"},     {JobState::failed, "failed"},
    {JobState::refused, "refused"},
}};
constexpr std::array<std::pair<Command, const char*>, 5> kCommands{{
    {Command::start, "start"}, {Command::pause, "pause"},     {Command::resume, "resume"},
    {Command::cancel, "cancel"}, {Command::dequeue, "dequeue"},
}};

template <class E, std::size_t N>
const char* name_in(const std::array<std::pair<E, const char*>, N>& table, E e) {
  for (const auto& [k, v] : table)
    if (k == e) return v;
  return "?";
}

template <class E, std::size_t N>
std::optional<E> value_in(const std::array<std::pair<E, const char*>, N>& table, std::string_view s) {
  for (const auto& [k, v] : table)
    if (s == v) return k;
  return std::nullopt;
}

}  // namespace

const char* to_string(JobState s) { return name_in(kStates, s); }
std::optional<JobState> parse_job_state(std::string_view s) { return value_in(kStates, s); }
const char* to_string(Command c) { return name_in(kCommands, c); }
std::optional<Command> parse_command(std::string_view s) { return value_in(kCommands, s); }

bool allowed(Command c, JobState s) {
  switch (c) {
    case Command::start: return s == JobState::ready;
    case Command::dequeue: return s == JobState::queued;
    case Command::pause: return s == JobState::building;
    case Command::resume: return s == JobState::paused || s == JobState::failed;
    case Command::cancel:
      return s == JobState::slicing || s == JobState::ready || s == JobState::queued ||
             s == JobState::building || s == JobState::paused;
  }
  return false;
}

}  // namespace cloudrp::console
