#pragma once
// The bundled data the tests plan with: the ring-and-card class's folder and the PR2-like
// robot, loaded once per test program.
#include <filesystem>
#include <memory>

#include "tangle/robot/RobotModel.h"

namespace tangle::test {

inline const std::filesystem::path kRingCard = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card";

inline std::shared_ptr<const robot::RobotModel> bundledRobot() {
  static const auto model =
      robot::RobotModel::load(std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.urdf",
                              std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.srdf");
  return model;
}

}  // namespace tangle::test
