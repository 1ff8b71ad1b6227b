#include "tangle/scene/SceneLoader.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "tangle/scene/ProblemCatalog.h"
#include "tangle/scene/ShapeReader.h"
#include "tangle/scene/YamlReader.h"

namespace tangle::scene {
namespace {

void checkHeader(const YamlField& root, const std::string& format, int version) {
  const YamlField f = root.at("format");
  if (f.string() != format) f.fail("expected '" + format + "', got '" + f.string() + "'");
  const YamlField v = root.at("version");
  if (v.integer() != version)
    v.fail("this build reads version " + std::to_string(version) + ", the file has " + v.string());
}

geometry::Pose readPoseFields(const YamlField& f) {
  const auto position = f.at("position");
  const auto xyz = position.vec3();
  for (double x : xyz)
    if (std::abs(x) > kMaxLength)
      position.fail("each coordinate must lie within " + std::to_string(static_cast<int>(kMaxLength)) +
                    " m of the origin");
  std::array<double, 4> wxyz{1, 0, 0, 0};
  if (auto o = f.find("orientation")) wxyz = o->unitQuaternion();
  return geometry::poseFromXyzWxyz(xyz, wxyz);
}

geometry::Pose readPose(const YamlField& f) {
  f.allowOnly({"position", "orientation"});
  return readPoseFields(f);
}

// `robot: NAME` (a bundled robot) or `robot: {urdf: FILE, srdf: FILE, joint_limits: FILE}`.
RobotFiles readRobot(const YamlField& f) {
  if (f.isScalar()) {
    try {
      return bundledRobot(f.string(), f.file());
    } catch (const SceneError& e) {
      f.fail(e.message());
    }
  }
  f.allowOnly({"urdf", "srdf", "joint_limits"});
  RobotFiles files{f.at("urdf").existingFile(), f.at("srdf").existingFile(), {}};
  if (const auto limits = f.find("joint_limits")) files.joint_limits = limits->existingFile();
  return files;
}

void requireName(const YamlField& f, std::set<std::string>& taken) {
  const std::string name = f.string();
  if (name.empty()) f.fail("name must not be empty");
  if (!taken.insert(name).second) f.fail("name '" + name + "' is used twice");
}

}  // namespace

namespace {
std::shared_ptr<const Scene> readScene(const std::filesystem::path& path);
Problem readProblem(const std::filesystem::path& path, const std::filesystem::path& scene_override);
}  // namespace

// Every way a file can be wrong is one SceneError; a YAML conversion the field checks missed
// is caught here rather than escaping as yaml-cpp's own exception.
std::shared_ptr<const Scene> loadScene(const std::filesystem::path& path) {
  try {
    return readScene(path);
  } catch (const YAML::Exception& e) {
    throw SceneError(path, e.mark.is_null() ? 0 : e.mark.line + 1, "", "unexpected YAML: " + e.msg);
  }
}

Problem loadProblem(const std::filesystem::path& path, const std::filesystem::path& scene_override) {
  try {
    return readProblem(path, scene_override);
  } catch (const YAML::Exception& e) {
    throw SceneError(path, e.mark.is_null() ? 0 : e.mark.line + 1, "", "unexpected YAML: " + e.msg);
  }
}

namespace {
std::shared_ptr<const Scene> readScene(const std::filesystem::path& path) {
  const std::filesystem::path file = std::filesystem::absolute(path).lexically_normal();
  const YamlField root = YamlField::loadFile(file);
  root.allowOnly({"format", "version", "name", "robot", "robot_pose", "obstacles", "object", "reference_frame", "poses",
                  "roadmap", "sampling", "contact_tests"});
  checkHeader(root, "tangle-scene", kSceneFormatVersion);

  auto scene = std::make_shared<Scene>();
  scene->file = file;
  scene->name = root.at("name").string();

  if (auto robot = root.find("robot")) scene->robot = readRobot(*robot);
  if (auto p = root.find("robot_pose")) scene->robot_pose = readPose(*p);

  std::set<std::string> names;
  if (auto obstacles = root.find("obstacles")) {
    for (const auto& o : obstacles->sequence()) {
      o.allowOnly({"name", "shape", "pose", "fixture"});
      Obstacle obstacle;
      requireName(o.at("name"), names);
      obstacle.name = o.at("name").string();
      obstacle.shape = readShape(o.at("shape"));
      if (auto p = o.find("pose")) obstacle.pose = readPose(*p);
      if (auto fx = o.find("fixture")) obstacle.fixture = fx->boolean();
      scene->obstacles.push_back(std::move(obstacle));
    }
  }

  const YamlField object = root.at("object");
  object.allowOnly({"name", "shape", "grasps"});
  requireName(object.at("name"), names);
  scene->object.name = object.at("name").string();
  scene->object.shape = readShape(object.at("shape"));
  // The grasp file may not exist yet (tangle grasps generate writes it); level 2 checks it.
  if (auto g = object.find("grasps")) scene->object.grasps_file = g->filePath();

  if (auto roadmap = root.find("roadmap")) scene->roadmap_file = roadmap->filePath();
  if (auto sampling = root.find("sampling")) {
    // The plug-in's name and its parameters (numbers); which plug-ins and parameters exist is
    // the builder's to say (object_planning::samplingPlugins), when it is asked to build.
    sampling->requireMap();
    PluginDeclaration d;
    d.plugin = sampling->at("plugin").string();
    d.where = sampling->file().string() + ":" + std::to_string(sampling->line()) + ": " + sampling->path();
    for (const auto& [key, value] : sampling->members())
      if (key != "plugin") d.parameters[key] = value.number();
    scene->sampling = std::move(d);
  }
  if (auto contact = root.find("contact_tests")) {
    for (const auto& name : contact->sequence()) {
      const auto& named = scene->contact_plugins;
      if (std::find(named.begin(), named.end(), name.string()) != named.end()) name.fail("listed twice");
      try {
        (void)collision::contactTestPlugin(name.string());
      } catch (const std::invalid_argument& e) {
        name.fail(e.what());
      }
      scene->contact_plugins.push_back(name.string());
    }
    scene->contact_tests = collision::contactTestsWith(scene->contact_plugins);
  }

  if (auto frame = root.find("reference_frame")) {
    scene->reference_frame = frame->string();
    if (scene->findObstacle(scene->reference_frame) == nullptr)
      frame->fail("no obstacle named '" + scene->reference_frame + "'");
  }

  if (auto poses = root.find("poses")) {
    for (const auto& [name, p] : poses->members()) {
      p.allowOnly({"frame", "position", "orientation"});
      NamedPose named;
      named.frame = scene->reference_frame;
      if (auto fr = p.find("frame")) {
        named.frame = fr->string();
        if (named.frame != "world" && scene->findObstacle(named.frame) == nullptr)
          fr->fail("no obstacle named '" + named.frame + "' (a frame is an obstacle's name or 'world')");
      }
      named.pose = readPoseFields(p);
      scene->poses.emplace(name, named);
    }
  }
  return scene;
}

geometry::Pose readObjectPose(const YamlField& f, const Scene& scene, std::string& label, std::string& frame) {
  if (f.isScalar()) {
    label = f.string();
    if (scene.poses.count(label) == 0) f.fail("no pose named '" + label + "' in " + scene.file.string());
    frame = scene.poses.at(label).frame;
    return scene.worldPose(label);
  }
  // Inline poses are given in the scene's reference frame, like named poses without a frame.
  label = "inline";
  frame = scene.reference_frame;
  return scene.referencePose() * readPose(f);
}

void requireFree(const YamlField& f, ObjectWorld& ow, const geometry::Pose& pose, const std::string& label) {
  ow.world->setPose(ow.object, pose);
  if (auto contact = ow.world->firstContact(ow.object))
    f.fail("object pose '" + label + "' is in collision with '" + ow.world->name(contact->b) + "'");
}

Problem readProblem(const std::filesystem::path& path, const std::filesystem::path& scene_override) {
  Problem problem;
  problem.file = std::filesystem::absolute(path).lexically_normal();
  const YamlField root = YamlField::loadFile(problem.file);
  root.allowOnly({"format", "version", "name", "scene", "start", "goal", "via", "robot", "robot_pose",
                  "robot_placement", "robot_start", "rest_state", "time_limit"});
  checkHeader(root, "tangle-problem", kProblemFormatVersion);
  problem.name = root.at("name").string();
  problem.scene = scene_override.empty() ? loadScene(root.at("scene").existingFile()) : loadScene(scene_override);
  const Scene& scene = *problem.scene;

  const YamlField start = root.at("start");
  const YamlField goal = root.at("goal");
  problem.start = readObjectPose(start, scene, problem.start_label, problem.start_frame);
  problem.goal = readObjectPose(goal, scene, problem.goal_label, problem.goal_frame);
  std::vector<YamlField> via;
  if (auto v = root.find("via")) via = v->sequence();
  if (via.size() > kMaxVia) root.at("via").fail("at most " + std::to_string(kMaxVia) + " poses");
  for (const auto& v : via) {
    problem.via_labels.emplace_back();
    problem.via_frames.emplace_back();
    problem.via.push_back(readObjectPose(v, scene, problem.via_labels.back(), problem.via_frames.back()));
  }

  if (auto rs = root.find("robot_start")) {
    rs->allowOnly({"state", "joints"});
    if (auto s = rs->find("state")) problem.robot_start.state = s->string();
    if (auto joints = rs->find("joints"))
      for (const auto& [joint, value] : joints->members()) problem.robot_start.joints[joint] = value.number();
  }
  if (auto r = root.find("robot")) problem.robot = readRobot(*r);
  if (auto p = root.find("robot_pose")) problem.robot_pose = readPose(*p);
  if (auto rp = root.find("robot_placement")) {
    rp->allowOnly({"search", "max_shift", "max_turn", "joints"});
    RobotPlacementSpec spec;
    if (auto f = rp->find("search")) spec.search = f->boolean();
    if (auto f = rp->find("max_shift")) {
      spec.max_shift = f->nonNegative();
      if (*spec.max_shift > kMaxPlacementShift)
        f->fail("at most " + std::to_string(static_cast<int>(kMaxPlacementShift)) + " m");
    }
    if (auto f = rp->find("max_turn")) {
      const double deg = f->nonNegative();
      if (deg > 180.0) f->fail("at most 180 (degrees)");
      spec.max_turn = deg * M_PI / 180.0;
    }
    if (auto f = rp->find("joints"))
      for (const auto& j : f->sequence()) spec.joints.push_back(j.string());
    problem.robot_placement = spec;
  }
  if (auto r = root.find("rest_state")) {
    problem.rest_state = r->string();
    if (problem.rest_state.empty()) r->fail("must name a group state of the robot's SRDF");
  }
  if (auto t = root.find("time_limit")) {
    problem.time_limit = t->positive();
    if (problem.time_limit > kMaxTimeLimit)
      t->fail("at most " + std::to_string(static_cast<int>(kMaxTimeLimit)) + " s");
  }

  ObjectWorld ow = buildObjectWorld(scene);
  requireFree(start, ow, problem.start, problem.start_label);
  requireFree(goal, ow, problem.goal, problem.goal_label);
  for (std::size_t i = 0; i < via.size(); ++i) requireFree(via[i], ow, problem.via[i], problem.via_labels[i]);
  return problem;
}

}  // namespace
}  // namespace tangle::scene
