// libFuzzer: the robot description loader. The input is tried as a URDF (with the bundled
// SRDF) and as an SRDF (with the bundled URDF): each loads or throws scene::SceneError.
#include "fuzz_common.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/SceneError.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path robots = std::filesystem::path(TANGLE_SOURCE_DIR) / "robots";
  const auto urdf = tangle::fuzz::writeInput("input.urdf", data, size);
  const auto srdf = tangle::fuzz::writeInput("input.srdf", data, size);
  try {
    const auto model = tangle::robot::RobotModel::load(urdf, robots / "pr2_dual_arm.srdf");
    (void)tangle::robot::grippingArms(*model);
  } catch (const tangle::scene::SceneError&) {
  }
  try {
    const auto model = tangle::robot::RobotModel::load(robots / "pr2_dual_arm.urdf", srdf);
    (void)tangle::robot::grippingArms(*model);
    tangle::robot::requireGrippingArms(*model, "tucked");
  } catch (const tangle::scene::SceneError&) {
  }
  return 0;
}
