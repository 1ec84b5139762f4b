// The background slicing of a cloud job (console_service.h; slice_upload.h does the work).
#include <fmt/format.h>

#include "console/console_job.h"
#include "console/console_service.h"
#include "console/slice_upload.h"
#include "slicer/cloud/read_cloud.h"

namespace cloudrp::console {
namespace {

struct SliceStopped {};  // thrown from the progress callback: the console stops, or cancel

}  // namespace

void ConsoleService::start_slicing(const std::shared_ptr<Job>& j) {
  slicers_.emplace_back([this, j] { slice(j); });
}

void ConsoleService::slice(std::shared_ptr<Job> j) {
  MachineSlot* s = nullptr;
  std::string upload, name;
  nlohmann::json settings;
  {
    std::lock_guard lock(mu_);
    s = slot(j->rec.machine);
    upload = j->rec.upload;
    name = j->rec.name;
    settings = j->rec.settings;
  }
  try {
    const PointCloud cloud = read_cloud_from_memory(uploads_.read(upload), name);
    auto last = Clock::now();
    const SlicedUpload out = slice_for_machine(cloud, settings, s->m->profile(), [&](double f) {
      std::lock_guard lock(mu_);
      if (stopping_ || j->cancel_slicing) throw SliceStopped{};
      j->slice_progress = f;
      if (Clock::now() - last > std::chrono::milliseconds(200)) {
        last = Clock::now();
        hub_.publish({{"type", "slicing"}, {"job", j->rec.id}, {"fraction", f}});
      }
    });
    write_file(job_dir(j->rec.id) / "error.svg", out.error_svg);
    write_file(job_dir(j->rec.id) / "thickness.svg", out.thickness_svg);
    write_file(job_dir(j->rec.id) / "slice.json", out.summary.dump(1));
    const std::string cli = uploads_.put(out.cli, "cli");
    std::lock_guard lock(mu_);
    j->slice_summary = out.summary;
    j->rec.cli = cli;
    event(*j, "sliced", "server",
          fmt::format("{} layers, scan -> part {:.4f} mm, part -> scan {:.4f} mm (tol {} mm{}), {:.1f} s",
                      out.summary["layers"].get<std::size_t>(), out.summary["max_error_mm"].get<double>(),
                      out.summary["part_error_mm"].get<double>(), settings["tol"].get<double>(),
                      out.summary["within_tol"].get<bool>() ? "" : ": NOT within it",
                      out.summary["seconds"].get<double>()));
    plan_into(*j);
    if (j->plan)
      set_state(*j, JobState::ready, "server", fmt::format("planned: {} layers", j->rec.layers));
    else
      set_state(*j, JobState::refused, "server", j->rec.error);
  } catch (const SliceStopped&) {
    std::lock_guard lock(mu_);
    if (j->cancel_slicing) set_state(*j, JobState::aborted, "operator", "slicing cancelled");
  } catch (const std::exception& e) {
    std::lock_guard lock(mu_);
    j->rec.error = e.what();
    set_state(*j, JobState::failed, "server", std::string("slicing failed: ") + e.what());
  }
}


}  // namespace cloudrp::console
