// The job states of the durable queue and the ways an attempt ends, with the one name table
// the SQL, the API, the pages and the CLI share (the names are what the store holds).
//
//   queued -> running -> done | diverged | failed | cancelled, and back to queued when an
//   attempt is interrupted (drain, window, restart) or fails with retries left.
#pragma once

#include <ostream>
#include <string>

#include "common/enum_names.hpp"

namespace settler::orchestrator {

enum class JobState { queued, running, done, diverged, failed, cancelled };
inline constexpr std::size_t kJobStates = 6;  // the table below has one name for each

inline const EnumNames<JobState>& enum_names(JobState) {
  static const EnumNames<JobState> t{
      {JobState::queued, "queued"}, {JobState::running, "running"},
      {JobState::done, "done"},     {JobState::diverged, "diverged"},
      {JobState::failed, "failed"}, {JobState::cancelled, "cancelled"}};
  return t;
}

// How an attempt ended, as the worker pool saw it (the attempts table's "outcome").
enum class AttemptEnd { done, diverged, failed, interrupted, killed, cancelled, lost };

inline const EnumNames<AttemptEnd>& enum_names(AttemptEnd) {
  static const EnumNames<AttemptEnd> t{
      {AttemptEnd::done, "done"},     {AttemptEnd::diverged, "diverged"},
      {AttemptEnd::failed, "failed"}, {AttemptEnd::interrupted, "interrupted"},
      {AttemptEnd::killed, "killed"}, {AttemptEnd::cancelled, "cancelled"},
      {AttemptEnd::lost, "lost"}};
  return t;
}

// A campaign is active until cancelled (a retry of one of its jobs makes it active again).
enum class CampaignState { active, cancelled };

inline const EnumNames<CampaignState>& enum_names(CampaignState) {
  static const EnumNames<CampaignState> t{{CampaignState::active, "active"},
                                          {CampaignState::cancelled, "cancelled"}};
  return t;
}

inline std::ostream& operator<<(std::ostream& o, JobState s) {
  return o << name_of(s);
}
inline std::ostream& operator<<(std::ostream& o, AttemptEnd e) {
  return o << name_of(e);
}

// A state as an SQL string literal ('queued'); the names are fixed words, never input.
template <class E>
std::string sql_literal(E e) {
  return fmt::format("'{}'", name_of(e));
}

}  // namespace settler::orchestrator
