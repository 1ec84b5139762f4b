// job_record.h — what the console keeps of one job, in memory and in its database.
//
// kind "cli": the upload is the job; "cloud": the upload is a point cloud, sliced with
// `settings` ({"tol","method","min_layer","max_layer","build_dir"}, mm) into `cli`.
// File names are the stored files' names under STATE/uploads (content hashes), never the
// operator's; `name` is the operator's file name, for display only. Times are UTC,
// ISO 8601. Plain data.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "console/job_state.h"

namespace cloudrp::console {

struct JobRecord {
  std::int64_t id = 0;
  std::string name;            // the operator's file name (display only)
  std::string machine;         // machine id
  std::string kind = "cli";    // "cli" or "cloud"
  std::string upload;          // stored upload, a name under STATE/uploads
  std::string cli;             // stored CLI file of the job (the upload for kind cli)
  nlohmann::json settings = nlohmann::json::object();  // slicing settings (kind cloud)
  JobState state = JobState::ready;
  std::size_t layers = 0;      // planned layers (0 until planned)
  std::size_t layers_built = 0;
  std::int64_t queue_pos = 0;  // order in the machine's queue (smaller first)
  std::string error;           // why refused or failed, one line
  nlohmann::json plan = nlohmann::json::object();      // plan_json.h
  std::string created, updated;
};

// "2026-12-19T18:42:07.123Z"
std::string utc_now();

}  // namespace cloudrp::console
