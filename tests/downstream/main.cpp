// A user's program built against the INSTALLED vkc: the umbrella header compiles, the shipped models are found
// (through the package's vkc_MODELS_DIR and through vkc::modelsDirectory()), the robot loads and moves, and the
// installed scene files load (the scene-file reader's dependency, nlohmann-json, comes with find_package(vkc)).
#include <vkc/vkc.hpp>

#include <filesystem>
#include <iostream>

int main() {
  namespace fs = std::filesystem;
  const fs::path from_cmake = VKC_INSTALLED_MODELS_DIR;  // ${vkc_MODELS_DIR} from find_package(vkc)
  const fs::path found = vkc::modelsDirectory();         // the library's own lookup
  vkc::Model robot = vkc::loadUrdf((from_cmake / "husky_ur5e.urdf").string());
  vkc::Data data(robot);
  vkc::forwardKinematics(robot, data, robot.neutralConfiguration());
  const Eigen::Vector3d ee = vkc::linkPose(robot, data, robot.linkIndex("ee_link")).translation();
  const vkc::Scene door = vkc::doorRoomScene(from_cmake.string());
  const bool ok = fs::equivalent(from_cmake, found) && robot.nq() == 6 && ee.norm() > 0.5 &&
                  door.tasks.size() == 1 && door.tasks[0].actions.size() == 1;
  std::cout << "vkc downstream: " << robot.name() << " with nq = " << robot.nq() << " loaded from " << from_cmake
            << " (library lookup: " << found << "), ee_link at " << ee.transpose() << ", scene '" << door.name
            << "' with task '" << door.tasks[0].name << "'" << (ok ? " -- ok" : " -- WRONG")
            << "\n";
  return ok ? 0 : 1;
}
