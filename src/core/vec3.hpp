#pragma once
// Vec3: the one 3-vector type of meltdem (Eigen, SI units).
#include <Eigen/Core>

namespace meltdem {
using Vec3 = Eigen::Vector3d;
using Vec3i = Eigen::Vector3i;
}  // namespace meltdem
