// slope_shift.h — how far a wall point moves, horizontally, when it slides along its
// tangent plane to another height: the cross-section of a sloped surface at height z_m
// passes through p_xy + (z_m − p_z) · shift(p).
//
// For a unit normal n with horizontal part n_h (|n_h| > 0): shift = −n_z · n_h / |n_h|²
// (mm per mm of height; independent of the normal's sign). A wall at slope θ from the
// vertical moves tan θ per mm. Near-horizontal surfaces (|n_h| < min_horizontal) get 0:
// they are caps' business, not walls'; so do points whose normal is a blend across an
// edge or corner (surface variation above max_variation), where no tangent plane
// continues; the shift is capped at max_shift per mm (and the caller caps the move).
// A shift no larger than noise_factor times its own standard error (from the normal's,
// tilt_sd: a normal fitted from a few noisy points of a sparse scan tilts by chance) is
// 0: on a thick slab a chance tilt of 0.1 moves a vertical wall's points 0.1 mm per mm
// from the mid-plane, and the walls traced from them wander by as much.
// Input: unit normals (zero vector: unknown → 0), their surface variation and standard
// error (either may be empty); output per point, mm/mm.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace cloudrp {

std::vector<Eigen::Vector2f> slope_shift(const std::vector<Eigen::Vector3f>& normals,
                                         const std::vector<float>& variation,
                                         double max_variation = 0.05, double min_horizontal = 0.3,
                                         double max_shift = 2.0,
                                         const std::vector<float>& tilt_sd = {}, double noise_factor = 2.0);

}  // namespace cloudrp
