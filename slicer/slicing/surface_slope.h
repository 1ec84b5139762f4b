// surface_slope.h — how horizontal the cloud's surface is around each point.
//
// Input: build-frame points (#P by 3, mm) and a scale h (mm; the shape tolerance ε is the
// scale that matters). Output: for every point, |n_z| of the local surface normal
// (1: horizontal surface such as a flat top, 0: vertical wall), as float.
//
// The normal comes from the covariance of the points in the 3×3×3 block of cubic voxels
// (edge h) around the point's voxel — a principal-component estimate at scale ~h that
// costs O(P) after one sort of the voxel keys, instead of a k-nearest-neighbour search
// per point. Voxels with fewer than 4 points in their block get |n_z| = 0 (no evidence
// of a surface; treated as wall). Deterministic.
//
// Used by the slicer to tell the points a horizontal cap of the layered solid can hold
// (near-horizontal surfaces: flat tops, bottoms, steps, the poles of round bodies) from
// the points the contours must fit (walls).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slicer/cloud/point_cloud.h"

namespace cloudrp {

std::vector<float> surface_slope(const CloudPoints& build_points, double scale_mm);

// The unit normals themselves, by the same estimate, unoriented (sign chosen so that
// n_z >= 0); zero where a block has fewer than 4 points. `variation` (optional) gets the
// block's surface variation λ0 / (λ0+λ1+λ2): near 0 on a plane, large across an edge or
// a corner, where the normal is a blend of two faces' (1 where unknown).
// `tilt_sd` (optional) gets the normal's standard error (rad), sqrt(λ0 / (λ1 · n)) over
// the block's n points (inf where unknown, and from fewer than 10 points, whose spread
// is itself too uncertain): the tilt that noise alone gives a normal fitted from few
// points.
std::vector<Eigen::Vector3f> surface_normals(const CloudPoints& build_points, double scale_mm,
                                             std::vector<float>* variation = nullptr,
                                             std::vector<float>* tilt_sd = nullptr);

}  // namespace cloudrp
