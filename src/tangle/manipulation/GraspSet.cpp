#include "tangle/manipulation/GraspSet.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include "tangle/collision/Shape.h"
#include "tangle/scene/YamlReader.h"
#include "tangle/util/AtomicFile.h"

namespace tangle::manipulation {

geometry::Pose GraspSet::preGrasp(const Grasp& grasp) const {
  geometry::Pose back = geometry::Pose::Identity();
  back.translation() = Eigen::Vector3d(-pre_grasp_distance, 0, 0);
  return grasp.object_T_tool * back;
}

GraspSet loadGraspSet(const std::filesystem::path& path) {
  GraspSet set;
  set.file = std::filesystem::absolute(path).lexically_normal();
  const auto root = scene::YamlField::loadFile(set.file);
  root.allowOnly({"format", "version", "object", "pre_grasp_distance", "finger_open", "finger_closed",
                  "finger_openings", "fit_tolerance", "grasps"});
  const auto format = root.at("format");
  if (format.string() != "tangle-grasps") format.fail("expected 'tangle-grasps'");
  const auto version = root.at("version");
  if (version.integer() != 1) version.fail("this build reads version 1");
  set.object = root.at("object").string();
  if (auto d = root.find("pre_grasp_distance")) set.pre_grasp_distance = d->nonNegative();
  if (auto f = root.find("finger_open")) set.finger_open = f->nonNegative();
  if (auto f = root.find("finger_closed")) set.finger_closed = f->nonNegative();
  if (set.finger_closed > set.finger_open) root.at("finger_closed").fail("must not exceed finger_open");
  if (auto list = root.find("finger_openings")) {
    for (const auto& v : list->sequence()) {
      const double o = v.number();
      if (o <= set.finger_closed || o > set.finger_open)
        v.fail("an opening must lie above finger_closed (" + std::to_string(set.finger_closed) +
               ") and at most finger_open (" + std::to_string(set.finger_open) + ")");
      if (!set.finger_openings.empty() && o >= set.finger_openings.back())
        v.fail("openings are listed widest first, each narrower");
      set.finger_openings.push_back(o);
    }
    if (set.finger_openings.empty()) list->fail("list at least one opening");
  } else {
    set.finger_openings = {set.finger_open, set.finger_closed + (set.finger_open - set.finger_closed) / 3};
  }
  if (auto t = root.find("fit_tolerance")) set.fit_tolerance = t->nonNegative();
  std::set<std::string> names;
  for (const auto& g : root.at("grasps").sequence()) {
    g.allowOnly({"name", "position", "orientation", "finger_closed"});
    Grasp grasp;
    grasp.name = g.at("name").string();
    if (!names.insert(grasp.name).second) g.at("name").fail("grasp name '" + grasp.name + "' is used twice");
    grasp.object_T_tool = geometry::poseFromXyzWxyz(g.at("position").vec3(), g.at("orientation").unitQuaternion());
    if (auto f = g.find("finger_closed")) {
      grasp.finger_closed = f->nonNegative();
      const double lowest_opening = *std::min_element(set.finger_openings.begin(), set.finger_openings.end());
      if (*grasp.finger_closed >= lowest_opening)
        f->fail("a grasp's finger_closed must lie below every opening (the narrowest is " +
                std::to_string(lowest_opening) + ")");
    }
    set.grasps.push_back(grasp);
  }
  if (set.grasps.empty()) root.at("grasps").fail("no grasps");
  return set;
}

void requireGraspsFit(const GraspSet& grasps, const scene::ManipulatedObject& object) {
  if (grasps.object != object.name)
    throw scene::SceneError(grasps.file, 0, "object",
                            "the grasps are for '" + grasps.object + "', the scene's object is '" + object.name + "'");
  for (const auto& g : grasps.grasps) {
    const double d = collision::signedDistance(object.shape.shape, g.object_T_tool.translation());
    if (d > grasps.fit_tolerance) {
      char text[256];
      std::snprintf(text, sizeof text,
                    "grasp '%s': its tool point lies %.1f mm outside the %s '%s' (at most %.1f mm: fit_tolerance)",
                    g.name.c_str(), 1e3 * d, object.shape.type.c_str(), object.name.c_str(),
                    1e3 * grasps.fit_tolerance);
      throw scene::SceneError(grasps.file, 0, "grasps", text);
    }
  }
}

void saveGraspSet(const GraspSet& grasps, const std::filesystem::path& file, const std::vector<std::string>& header) {
  std::ostringstream out;
  out.precision(12);
  for (const auto& line : header) out << "# " << line << "\n";
  out << "format: tangle-grasps\nversion: 1\nobject: " << grasps.object << "\n";
  out << "pre_grasp_distance: " << grasps.pre_grasp_distance
      << "   # the approach starts this far back along tool x [m]\n";
  out << "finger_open: " << grasps.finger_open << "   # finger joint value when open\n";
  out << "finger_closed: " << grasps.finger_closed
      << "   # finger joint value when holding, where a grasp gives none\n";
  out << "finger_openings: [";
  for (std::size_t i = 0; i < grasps.finger_openings.size(); ++i) out << (i ? ", " : "") << grasps.finger_openings[i];
  out << "]\nfit_tolerance: " << grasps.fit_tolerance << "\ngrasps:\n";
  out.setf(std::ios::fixed);
  out.precision(9);
  for (const auto& g : grasps.grasps) {
    const Eigen::Vector3d p = g.object_T_tool.translation();
    const Eigen::Quaterniond q = geometry::orientationOf(g.object_T_tool);
    out << "  - {name: " << g.name << ", position: [" << p.x() << ", " << p.y() << ", " << p.z() << "], orientation: ["
        << q.w() << ", " << q.x() << ", " << q.y() << ", " << q.z() << "]";
    if (g.finger_closed) out << ", finger_closed: " << *g.finger_closed;
    out << "}\n";
  }
  util::writeFileAtomically(file, out.str());
}

GraspSet loadGraspSetFor(const scene::Scene& scene) {
  if (scene.object.grasps_file.empty())
    throw scene::SceneError(scene.file, 0, "object.grasps", "the object names no grasp file (level 2 needs one)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(scene.object.grasps_file, ec))
    throw scene::SceneError(scene.file, 0, "object.grasps",
                            "file not found: " + scene.object.grasps_file.string() + " (tangle grasps generate " +
                                scene.file.string() + " writes one)");
  auto set = loadGraspSet(scene.object.grasps_file);
  requireGraspsFit(set, scene.object);
  return set;
}

}  // namespace tangle::manipulation
