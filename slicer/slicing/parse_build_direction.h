// parse_build_direction.h — parse "X,Y,Z" (a build direction in cloud coordinates) for the
// commands that take --build-dir and the console's build_dir. Throws std::invalid_argument with a one-line message.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cloudrp {

inline Eigen::Vector3d parse_build_direction(const std::string& text) {
  Eigen::Vector3d d;
  std::stringstream ss(text);
  char c1 = 0, c2 = 0;
  if (!(ss >> d.x() >> c1 >> d.y() >> c2 >> d.z()) || c1 != ',' || c2 != ',' || !ss.eof() ||
      !d.allFinite() || d.norm() == 0.0)
    throw std::invalid_argument("--build-dir: expected three numbers X,Y,Z not all zero, got '" +
                                text + "'");
  return d;
}

}  // namespace cloudrp
