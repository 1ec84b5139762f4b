// cloudrp resample — a variable-thickness job as uniform layers, written as a CLI file,
// and with the cloud, what resampling cost in shape error.
//
//   cloudrp resample JOB.cli --thickness T -o OUT.cli [--binary]
//                    [--cloud CLOUD --tol EPS [--build-dir X,Y,Z]] [--json]
//
// The stack a fixed-thickness machine of thickness T is sent by `cloudrp send`
// (machine/resample_uniform.h): ceil(height / T) layers, each with the contours of the
// job layer holding its mid-height. The job's z values are read as `send` reads them
// (machine/layer_reading.h): an empty first layer at the platform ($$LAYER/0) is dropped;
// a vendor's file whose first layer lies at z = 0 with geometry gives slice heights, each
// layer building from its z up to the next (the last by the common spacing); otherwise
// each z is its layer's top. The reading used is printed (and in --json, "reading").
//
// With --cloud the cloud (read_cloud) is put in build coordinates (build_frame with the
// build direction, default +z: the direction as a unit vector in cloud coordinates
// becomes +z, the platform z = 0 touches the lowest point), which is where the job must
// have been sliced; then measure_shape_error gives, for the job as read and for OUT as
// read back from the file just written (what `send` will read), the overall figures —
// largest true 3D distance, points farther than ε, largest 2D distance, points outside
// the stack's z range — and per layer the points in its slab, their largest 3D and 2D
// distance and how many are farther than ε (the distance is the same LayeredSolid
// measure, counted per slab here because ShapeError counts only the total).
// --json prints one JSON object instead of the tables. Exits 1 for an unreadable job or
// cloud; 2 for unusable options.
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <Eigen/Core>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/command_registry.h"
#include "machine/layer_reading.h"
#include "machine/resample_uniform.h"
#include "slicer/cloud/read_cloud.h"
#include "slicer/error/layered_solid.h"
#include "slicer/error/shape_error.h"
#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_cli.h"
#include "slicer/slicing/build_frame.h"

namespace {

using namespace cloudrp;

struct ResampleOptions {
  std::string job;
  double thickness_mm = 0.0;
  std::string output;
  bool binary = false;
  std::string cloud;
  double tol_mm = 0.0;
  std::string build_dir = "0,0,1";
  bool json = false;
};

// One stack's shape error: measure_shape_error's figures plus points over ε per slab.
struct StackError {
  std::string file;
  const LayerStack* stack = nullptr;
  ShapeError e;
  std::vector<std::size_t> over_tol;  // per layer: points in its slab farther than ε
};

StackError measure(const std::string& file, const LayerStack& stack, const CloudPoints& pts,
                   double tol) {
  StackError s{file, &stack, measure_shape_error(stack, pts, tol), {}};
  s.over_tol.assign(stack.size(), 0);
  if (stack.empty() || pts.rows() == 0) return s;
  const LayeredSolid solid(stack);
  tbb::combinable<std::vector<std::size_t>> counts(
      [&] { return std::vector<std::size_t>(stack.size(), 0); });
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, pts.rows(), 4096),
                    [&](const tbb::blocked_range<Eigen::Index>& r) {
                      std::vector<std::size_t>& c = counts.local();
                      for (Eigen::Index i = r.begin(); i < r.end(); ++i) {
                        const Eigen::Vector3d p = pts.row(i).transpose();
                        const std::size_t k = solid.layer_of(p.z());
                        if (k < stack.size() && solid.distance(p, {}, tol) > tol) ++c[k];
                      }
                    });
  counts.combine_each([&](const std::vector<std::size_t>& c) {
    for (std::size_t k = 0; k < c.size(); ++k) s.over_tol[k] += c[k];
  });
  return s;
}

// "X,Y,Z" as a direction; nullopt (and why) if it is not one.
std::optional<Eigen::Vector3d> parse_direction(const std::string& text, std::string* why) {
  std::istringstream in(text);
  Eigen::Vector3d d;
  char c1 = 0, c2 = 0;
  if (!(in >> d.x() >> c1 >> d.y() >> c2 >> d.z()) || c1 != ',' || c2 != ',' ||
      !(in >> std::ws).eof()) {
    *why = fmt::format("'{}' is not X,Y,Z", text);
    return std::nullopt;
  }
  if (!d.allFinite() || d.norm() == 0.0) {
    *why = fmt::format("'{}' is not a direction (zero or not finite)", text);
    return std::nullopt;
  }
  return d;
}

nlohmann::json to_json(const StackError& s) {
  nlohmann::json layers = nlohmann::json::array();
  for (std::size_t k = 0; k < s.stack->size(); ++k) {
    const LayerShapeError& L = s.e.layers[k];
    layers.push_back({{"index", k}, {"z_bottom", s.stack->z_bottom(k)},
                      {"z_top", s.stack->layers[k].z_top}, {"points", L.points},
                      {"max_3d", L.err_3d}, {"over_tol", s.over_tol[k]}, {"max_2d", L.err_2d}});
  }
  return {{"file", s.file},
          {"layer_count", s.stack->size()},
          {"height", s.stack->height()},
          {"max_3d", s.e.max_3d},
          {"over_tol", s.e.over_tol},
          {"max_2d", s.e.max_2d},
          {"outside", s.e.outside},
          {"max_3d_outside", s.e.max_3d_outside},
          {"worst_point", s.e.worst_point},
          {"layers", std::move(layers)}};
}

void print_layers(const StackError& s, const std::string& title) {
  fmt::print("\n{} ({}), per layer:\n", title, s.file);
  fmt::print("  {:>5}  {:>9}  {:>9}  {:>7}  {:>9}  {:>7}  {:>9}\n", "layer", "z_bottom", "z_top",
             "points", "max 3D", "over ε", "max 2D");
  for (std::size_t k = 0; k < s.stack->size(); ++k) {
    const LayerShapeError& L = s.e.layers[k];
    fmt::print("  {:>5}  {:>9.4f}  {:>9.4f}  {:>7}  {:>9.5f}  {:>7}  {:>9.5f}\n", k,
               s.stack->z_bottom(k), s.stack->layers[k].z_top, L.points, L.err_3d,
               s.over_tol[k], L.err_2d);
  }
}

int run_resample(const ResampleOptions& o) {
  std::string why;
  const std::optional<Eigen::Vector3d> dir =
      o.cloud.empty() ? std::nullopt : parse_direction(o.build_dir, &why);  // checked at parse time

  LayerStack job = read_cli(o.job);
  const machine::LayerReading reading = machine::apply_layer_reading(job);
  const machine::UniformStack u = machine::resample_uniform(job, o.thickness_mm);
  CliWriteOptions w;
  w.binary = o.binary;
  write_cli(u.stack, o.output, w);

  nlohmann::json j = {{"job", o.job},
                      {"output", o.output},
                      {"thickness", o.thickness_mm},
                      {"reading", reading.describe()},
                      {"input_layers", job.size()},
                      {"input_height", job.height()},
                      {"layers", u.stack.size()},
                      {"height", u.stack.height()}};
  if (!o.json) fmt::print("reading: {}\n", reading.describe());
  if (!o.json)
    fmt::print("resampled {} layers ({:.3f} mm tall) into {} uniform {} mm layers ({:.3f} mm): {}\n",
               job.size(), job.height(), u.stack.size(), o.thickness_mm, u.stack.height(), o.output);
  if (!dir) {
    if (o.json) std::puts(j.dump().c_str());
    return 0;
  }

  const PointCloud cloud = read_cloud(o.cloud);
  const CloudPoints pts = build_frame(cloud.points, *dir).apply(cloud.points);
  // The file as written (CLI stores float32): exactly what `send` will read and build.
  LayerStack written = read_cli(o.output);
  machine::apply_layer_reading(written);
  const StackError in = measure(o.job, job, pts, o.tol_mm);
  const StackError out = measure(o.output, written, pts, o.tol_mm);

  if (o.json) {
    j["cloud"] = o.cloud;
    j["points"] = cloud.size();
    j["tol"] = o.tol_mm;
    j["build_dir"] = {dir->x(), dir->y(), dir->z()};
    j["input"] = to_json(in);
    j["resampled"] = to_json(out);
    std::puts(j.dump().c_str());
    return 0;
  }
  fmt::print("shape error against {} ({} points, build direction {}, ε = {} mm):\n", o.cloud,
             cloud.size(), o.build_dir, o.tol_mm);
  fmt::print("  {:<10} {:>6}  {:>9}  {:>7}  {:>9}  {:>7}\n", "", "layers", "max 3D", "over ε",
             "max 2D", "outside");
  for (const StackError* s : {&in, &out})
    fmt::print("  {:<10} {:>6}  {:>9.5f}  {:>7}  {:>9.5f}  {:>7}\n",
               s == &in ? "input" : "resampled", s->stack->size(), s->e.max_3d, s->e.over_tol,
               s->e.max_2d, s->e.outside);
  fmt::print("  resampling changed the largest 3D error by {:+.5f} mm and the points over ε by {:+}\n",
             out.e.max_3d - in.e.max_3d,
             static_cast<long long>(out.e.over_tol) - static_cast<long long>(in.e.over_tol));
  print_layers(in, "input");
  print_layers(out, "resampled");
  return 0;
}

}  // namespace

CLOUDRP_COMMAND(resample, 60,
                "Resample a job into uniform layers (what a fixed-thickness machine is sent)",
                [](CLI::App& sub) -> cloudrp::app::Runner {
                  auto o = std::make_shared<ResampleOptions>();
                  sub.add_option("job", o->job, "the job, a CLI file")->required()->check(CLI::ExistingFile);
                  sub.add_option("--thickness", o->thickness_mm, "uniform layer thickness, mm")
                      ->required()
                      ->check(CLI::PositiveNumber);
                  sub.add_option("-o,--output", o->output, "the uniform stack, a CLI file")->required();
                  sub.add_flag("--binary", o->binary, "write binary CLI (default ASCII)");
                  auto* cloud = sub.add_option("--cloud", o->cloud,
                                               "the cloud the job was sliced from: report the "
                                               "shape error of the job and of the result")
                                    ->check(CLI::ExistingFile);
                  auto* tol = sub.add_option("--tol", o->tol_mm, "ε, the shape tolerance, mm")
                                  ->check(CLI::PositiveNumber);
                  auto* bdir = sub.add_option("--build-dir", o->build_dir,
                                              "build direction X,Y,Z in cloud coordinates (default 0,0,1)")
                                  ->check(CLI::Validator(
                                      [](std::string& v) {
                                        std::string why;
                                        return parse_direction(v, &why) ? std::string() : why;
                                      },
                                      "X,Y,Z"));
                  cloud->needs(tol);
                  tol->needs(cloud);
                  bdir->needs(cloud);
                  sub.add_flag("--json", o->json, "print one JSON object");
                  return [o] { return run_resample(*o); };
                });
