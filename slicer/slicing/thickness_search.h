// thickness_search.h — build the layer stack from the bottom, each layer as thick as it
// can be while the tolerance holds both ways: its points within ε of the layered solid,
// and its own surface within ε of the scanned surface.
//
// For the layer starting at z_b:
//  1. Rough slicing (thesis §3.1): the thickest slab whose two halves meet the
//     band-width conditions R1, R2 <= band_tol (eqs. 3.2, 3.3), by bisection between the
//     minimum and maximum thickness.
//  2. Fine slicing: build the contours of a candidate slab (layer_contours.h) and measure
//     the true 3D distance of every point of the slab to the layered solid made of the
//     layers below and the candidate (layered_solid.h, without a cap on the candidate's
//     top unless it is the top layer, which keeps the measure conservative for the layers
//     still to come); and, when params.scan is set, the candidate's own surface — walls
//     over the full slab, the cap on its bottom plane against the layer below, its top
//     cap if it is the top layer — against the scanned surface (part_surface_error.h).
//     A candidate that fails by no more than ε/2 has its walls centred, vertex by vertex,
//     against the scanned surface over the slab's height (wall_centring.h), and is
//     judged again; if a wall still fails, the unmoved walls are moved as a whole toward
//     the surface (ε/4, ε/2) and judged again.
//     A slab no thicker than ε of mostly gentle points (80 % within 60° of level) whose
//     shadow — the columns with scanned surface above its mid-plane
//     (ColumnExtent::shadow) — lies within the layer below grown by ε (the part above is
//     nested: a dome, a crown) is read as that shadow first; an underside widening
//     upwards, as the shadow of the cloud below the mid-plane with its holes filled,
//     where that holds the layer below. If it fails, the walls' reading is judged as a
//     second reading, kept only if it holds.
//     Starting from the rough thickness (or the last layer's, if thicker), grow while
//     the layer holds (×1.15 and ×1.4 first, then ×grow; when even the minimum fails, thicker slabs are probed ×4 apart,
//     up to 4 rough thicknesses or 4ε: thinner is not always easier for the part's own
//     surface), then narrow the bracket between the thickest that held and the thinnest
//     that failed to `precision`. Candidates are judged two at
//     a time, in parallel — the same two whatever the thread count, so the result does
//     not depend on it; where the first's answer settles the round, the second stops at
//     its next stage, unread (Sizing::two).
//     The thesis restricted the band width to 0.7–0.9 ε so its polygons would converge;
//     here the measure is the arbiter, so no such margin is needed.
//  Points of the candidate that miss ε only for want of a cap on its top plane, and lie
//  within ε below it, are *pending*: whether the next layer leaves them under a cap
//  (A_k XOR A_k+1) or near its wall is known only once the next layer is built, so the
//  next layer's search must hold them too. If no thickness of the next layer can,
//  the search backtracks: the layer is re-sized strictly (no pending points), and if
//  the next layer still fails at its bottom cap, thinner (×0.7, twice); if none of
//  those helps, the first re-size stands.
//  If no thickness down to the minimum holds, the candidate judged that misses least,
//  measured whole (both halves; exact_miss), is taken, the thinnest on a tie, and the
//  layer is flagged (within_tol = false): the report shows it, nothing hides it.
//
// Thickness limits: [min_layer, max_layer]; with a machine step, every layer top lies
// on the grid z_platform + m·step. A candidate whose top lies within ε under the highest
// point is the top layer (its top cap holds the points above it; a cap at the very
// highest point would stand a rim's height above a dome).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <span>
#include <utility>
#include <limits>
#include <vector>

#include "slicer/error/layered_solid.h"
#include "slicer/error/part_surface_error.h"
#include "slicer/error/sample_cache.h"
#include "slicer/error/scan_surface.h"
#include "slicer/slicing/column_extent.h"
#include "slicer/slicing/layer_contours.h"
#include "slicer/slicing/z_sorted_cloud.h"

namespace cloudrp {

struct ThicknessSearchParams {
  double tol = 0.1;                 // ε, mm
  double min_layer = 0.04;          // mm
  double max_layer = std::numeric_limits<double>::infinity();  // mm
  double step = 0.0;                // machine thickness step, mm (0: any)
  double band_tol = 0.1;            // rough slicing band tolerance, mm (default ε)
  double cap_tol = 0.1;             // cap-candidate distance to a plane, mm (default ε)
  double precision = 0.04;          // relative precision of the fine search
  double grow = 2.0;                // growth factor of the fine search
  double contour_window = 0.1;      // walls of thinner slabs are fitted from this tall a window, mm
  std::size_t max_wall_points = 12000;  // contours of denser slabs are traced from a subsample
  LayerContourParams contour;       // contour construction
  // Part → scan: when set, every candidate's own surface (its walls over the full slab,
  // the cap on its bottom plane against the layer below, and its top cap if it is the
  // top layer) must lie within ε of this scanned surface too (part_surface_error.h).
  const ScanSurface* scan = nullptr;
  double min_wall_coverage = 0.9;   // walls accounting for fewer of their points are traced again (wall_coverage.h)
  double sliver_width = 0.0;        // loops of mean width 2·area/perimeter under this go, mm
  bool band_walls = false;          // a failing candidate's walls read again by area (band_walls.h)
  bool shadow_reading = false;      // a gentle slab under a nested part read first as the shadow
                                    // of the cloud above its mid-plane (ColumnExtent::shadow)
  int shadow_close_cells = 1;       // the shadow's closing, in cap cells (sampling gaps)
  double through_hole_reach = 0.0;  // > 0: regions cut back from the cloud's through-holes,
                                    // empty_columns(cloud, cap_cell, this) (empty_columns.h), mm
  std::span<const Eigen::Vector2f> slope_shift;  // per sorted index (slope_shift.h); may be empty
  // Per sorted index (may be empty): the surface is level within a few degrees. Where the
  // walls traced with the `flat` mask lose their points (a ring whose sloped stretches
  // the mask took for caps: a belly, a low dome), they are traced again with this one,
  // which leaves only level faces to the caps.
  std::span<const std::uint8_t> level;
  // Per sorted index (may be empty): the surface is gentle, within 60° of level. A slab of
  // mostly gentle points under a nested part (shadow_reading) is read as its shadow first.
  std::span<const std::uint8_t> gentle;
};

struct LayerChoice {
  double z_bottom = 0, z_top = 0;   // mm
  Paths contours;
  std::size_t points = 0;           // cloud points in the slab
  double rough_thickness = 0;       // from the band-width conditions, mm
  std::size_t candidates = 0;       // fine-search evaluations
  bool wall_fallback = false;       // --method ansas closed no loop here, or its loops failed where WAS's held: WAS's walls used
  bool within_tol = true;           // did both halves hold (scan → part conservatively)?
  LayerSurfaceError part;           // part → scan of the layer as judged (walls, bottom cap)
  bool top = false;
  bool strict = false;              // sized without pending points (after a backtrack)
  std::size_t pending_out = 0;      // points left for the next layer to hold
};

class ThicknessSearch {
 public:
  // flat: per sorted-cloud index, 1 where the surface is near-horizontal (may be empty).
  ThicknessSearch(const ZSortedCloud& cloud, std::vector<std::uint8_t> flat,
                  const ThicknessSearchParams& params, double z_platform = 0.0);

  // Build every layer, bottom to top. progress(z_top of the newest layer).
  std::vector<LayerChoice> run(const std::function<void(double)>& progress = {});

  const LayeredSolid& solid() const { return solid_; }

 private:
  struct Candidate {
    double t = 0, z_top = 0;
    bool top = false, ok = false;
    bool cancelled = false;      // stopped before its judgement ended (evaluate's cancel): no answer
    bool wall_fallback = false;  // ANSAS closed no loop, or failed where WAS held: WAS's walls
    Paths contours;
    std::size_t points = 0;
    std::vector<std::size_t> pending;  // sorted-cloud indices left for the next layer
    LayerSurfaceError part;            // its own surface against the scan
  };
  struct Built {
    LayerChoice choice;
    std::vector<std::size_t> pending_in;   // what it was given to hold
    std::vector<std::size_t> pending_out;  // what it leaves to the next
  };
  double snap_top(double z_top, bool up) const;
  // The top (mm) a candidate of thickness t gets on z_ (snapped to the step, at least the
  // minimum), and whether it is the top layer.
  std::pair<double, bool> candidate_top(double t) const;
  // The rough thickness (from the band-width conditions); *t_far (when not null): a
  // thicker one whose band holds past a thinner one's failure (a sparse scan), or -1.
  double rough_thickness(double t_max, double* t_far = nullptr) const;
  // Judge a candidate thickness for the layer on z_: const, so several run at once.
  // was_reading (ANSAS): where ANSAS's loops fail, read WAS's loops too, as WAS reads them (its own windows).
  // cancel (may be null): when it turns true, the judgement stops at its next stage and
  // the candidate comes back `cancelled`, its figures incomplete.
  Candidate evaluate(double t, bool strict, bool was_reading, const std::atomic<bool>* cancel = nullptr) const;
  // How far a candidate misses, measured whole (not to its first failure): the worst of
  // its own surface to the scan and of its slab's points and those left to it from below
  // to the solid, mm; +inf for an empty layer below the top. Past `bound` it stops: then
  // the figure is some distance over the bound, not the worst.
  double exact_miss(const Candidate& c, double bound = std::numeric_limits<double>::infinity()) const;
  bool holds(double z_top, bool top, bool strict, const LayeredSolid::ExtraLayer& layer,
             std::vector<std::size_t>& pending, std::size_t& failed_at) const;
  // Size the layer on z_. By ANSAS, sized again with WAS's reading where ANSAS's loops
  // fail (size_layer_once's was_reading) when no thickness held, or when one held at
  // under half the rough thickness; the sizing that holds (the thicker of two) stands.
  Built size_layer(bool strict);
  // One sizing, in four phases: the start (a candidate that holds, and the thinnest
  // known to fail), growth while it holds, the narrowing of the bracket between them,
  // and, where nothing held, the candidate that misses least.
  Built size_layer_once(bool strict, bool was_reading);
  class Sizing;  // the candidates of the layer being sized, each judged once
  struct Bracket {
    Candidate lo;     // the thickest known to hold (or, failing, the one that stands)
    double hi = -1;   // the thinnest thickness known to fail, mm; < 0: none
  };
  Bracket start_bracket(Sizing& sizing, double t_first, double t_rough, double t_far, double t_cap,
                        double remaining) const;
  void grow(Sizing& sizing, Bracket& br, double t_max) const;
  void narrow(Sizing& sizing, Bracket& br) const;
  void least_miss(const Sizing& sizing, Candidate& lo) const;
  Paths fill_enclosed_holes(const Paths& region, double z_top, bool top) const;
  void push_layer(double z_top, const Paths& contours);
  void pop_layer();

  CapDemands cap_demands(const HalfSlabs& slab, bool top, double z_top,
                         const LayeredSolid::ExtraLayer& walls) const;

  const ZSortedCloud& cloud_;
  std::vector<std::uint8_t> flat_;
  ThicknessSearchParams p_;
  double z_platform_;
  double z_;                            // top of the stack so far
  std::vector<std::size_t> pending_;    // given to the layer being sized
  double last_thickness_ = 0.0;         // of the layer sized last (warm start), mm
  double t_limit_ = std::numeric_limits<double>::infinity();  // a backtrack's cap on the next size_layer, mm
  LayeredSolid solid_;
  std::vector<Paths> regions_;          // the contours of solid_'s layers (caps need them)
  Paths through_holes_;                 // empty_columns(): no material there in any layer
  ColumnExtent columns_;                // lowest and highest point per column (holes)
  bool trace_ = false;                  // CLOUDRP_TRACE_SEARCH: one line per candidate on stderr
  // The band reading of a slab's walls (band_walls.h), by slab, fit window (mm) and mask
  // (1: the level mask): a pure function of them, asked again for the same candidate by
  // the narrowing and the backtrack. Shared by the two candidates judged side by side.
  mutable std::map<std::array<double, 5>, Paths> band_cache_;
  mutable std::mutex band_mutex_;
  // The cap samples of the layer being sized (its candidates share the bottom plane);
  // emptied when the next layer is sized.
  mutable SampleCache cap_cache_;
};

}  // namespace cloudrp
