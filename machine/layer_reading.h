// layer_reading.h — how a job file's layer heights are read: as the top of each layer
// (the CLI standard, our slicer), or as the height of the slice each layer starts at
// (vendors' files whose first layer lies at z = 0 with geometry).
//
// Input: the job as read_cli gives it (z_top = the file's $$LAYER z, z_platform = 0, or
// the first z if that is negative). Output: the job rewritten for the reading chosen,
// and the reading, with the sentence the plan prints. The rules, in order:
//   - layer 0 empty at zero thickness: the platform layer many writers put first. It is
//     dropped (drop_platform_layer.h) and every z is the top of its layer: `tops`.
//   - layer 0 with geometry at zero thickness (its z is the platform's), at least two
//     layers, every later z strictly above the one before: the file gives the height of
//     each slice, and a slice at the platform can only be the bottom of the first layer.
//     Read `slice_heights`: layer i builds from its z up to the next layer's z, the last
//     one by the file's common spacing (the most frequent spacing between consecutive
//     layers, to the nm; ties go to the thinner). The contours stay with their layer; the
//     built part stands one spacing above the file's top z. The vendors' samples in
//     tests/data/cli-samples (nTop, VulcanForms D, E, H: 0.05 mm apart) read so.
//   - anything else: z is the top of each layer, as the standard says: `tops`. A job
//     whose layers are out of order stays as it is, for job_check to refuse.
// O(layers). Never throws.
#pragma once

#include <string>

#include "core/layer_stack.h"

namespace cloudrp::machine {

struct LayerReading {
  enum class Kind { tops, slice_heights };
  Kind kind = Kind::tops;
  bool platform_layer_dropped = false;  // tops: an empty layer 0 at the platform went
  double spacing_mm = 0.0;              // slice_heights: the last layer's thickness
  double platform_mm = 0.0;             // slice_heights: the first layer's z, where it starts
  double file_top_mm = 0.0;             // slice_heights: the file's highest z

  // One sentence for the plan: which reading, and why.
  std::string describe() const;
};

LayerReading apply_layer_reading(LayerStack& job);

}  // namespace cloudrp::machine
