// units.h — lengths between the rooms, and the one tolerance at which two heights are
// the same.
//
// mm: the slicer, machine profiles, reports, everything a person reads. µm: profile
// figures and the machine's registers (whole micrometres). nm: the wire's integers and
// the contours' fixed-point coordinates (coord.h). The conversions round to the nearest
// whole unit where they give integers (llround: halves away from zero) and are exact
// the other way (an integer of nm or µm as a double, divided).
//
// kSameHeight_mm: two layer tops (or a top and a grid step) closer than this are one
// height — 1 nm, the coordinates' own resolution: nothing a file or the wire carries
// tells two such heights apart. The wire's own allowance for a machine's rounding of mm
// doubles (10 nm) is the protocol's (drivers/protocol/layer_payload.h), not this.
#pragma once

#include <cmath>
#include <cstdint>

namespace cloudrp::units {

inline constexpr double kNmPerMm = 1e6;
inline constexpr double kUmPerMm = 1e3;
inline constexpr double kSameHeight_mm = 1e-6;  // 1 nm

inline std::int64_t mm_to_nm(double mm) { return std::llround(mm * kNmPerMm); }
inline double nm_to_mm(double nm) { return nm / kNmPerMm; }
inline std::int64_t mm_to_um(double mm) { return std::llround(mm * kUmPerMm); }

// Whether two heights (mm) are one (within kSameHeight_mm).
inline bool same_height(double a_mm, double b_mm) { return std::fabs(a_mm - b_mm) <= kSameHeight_mm; }

// Whether x lies on the grid origin + k·step (any whole k), within tol: a thickness or a
// top on a machine's step. All in one unit (mm, or nm with a tolerance in nm); step > 0.
// The machine's checks, the profile's validation and the simulator all ask this.
inline bool on_step(double x, double step, double origin = 0.0, double tol = kSameHeight_mm) {
  const double k = (x - origin) / step;
  return std::fabs(k - std::round(k)) * step <= tol;
}

}  // namespace cloudrp::units
