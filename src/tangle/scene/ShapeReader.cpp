// The shapes of a scene file, one reader per primitive (docs/scene-format.md).
#include "tangle/scene/ShapeReader.h"

#include "tangle/geometry/MeshIO.h"
#include "tangle/geometry/TriangleMesh.h"

namespace tangle::scene {
namespace {

// The parameters as read, checked by the primitive's own validation (the error names the field).
template <class Params>
Params validated(const YamlField& f, const Params& p) {
  try {
    geometry::validate(p);
  } catch (const std::invalid_argument& e) {
    f.fail(e.what());
  }
  return p;
}

geometry::RingParams readRing(const YamlField& f) {
  f.allowOnly({"type", "major_radius", "minor_radius", "gap_angle", "major_segments", "minor_segments"});
  geometry::RingParams p;
  p.major_radius = f.at("major_radius").length();
  p.minor_radius = f.at("minor_radius").length();
  p.gap_angle = f.at("gap_angle").nonNegative();
  if (auto s = f.find("major_segments")) p.major_segments = s->integer();
  if (auto s = f.find("minor_segments")) p.minor_segments = s->integer();
  return validated(f, p);
}

geometry::CardParams readCard(const YamlField& f) {
  f.allowOnly({"type", "width", "height", "thickness", "holes", "boundary_segments"});
  geometry::CardParams p;
  p.width = f.at("width").length();
  p.height = f.at("height").length();
  p.thickness = f.at("thickness").length();
  if (auto s = f.find("boundary_segments")) p.boundary_segments = s->integer();
  p.holes.clear();
  if (auto holes = f.find("holes")) {
    for (const auto& h : holes->sequence()) {
      h.allowOnly({"center", "radius"});
      const auto c = h.at("center").vec2();
      p.holes.push_back({{c[0], c[1]}, h.at("radius").length()});
    }
  }
  return validated(f, p);
}

}  // namespace

ShapeSpec readShape(const YamlField& f) {
  f.requireMap();
  ShapeSpec spec;
  spec.type = f.at("type").string();
  const std::string& t = spec.type;
  if (t == "box") {
    f.allowOnly({"type", "size"});
    const auto s = f.at("size").lengthVec3();
    spec.shape = collision::Box{{s[0], s[1], s[2]}};
  } else if (t == "sphere") {
    f.allowOnly({"type", "radius"});
    spec.shape = collision::Sphere{f.at("radius").length()};
  } else if (t == "cylinder" || t == "capsule") {
    f.allowOnly({"type", "radius", "length"});
    const double r = f.at("radius").length();
    const double l = f.at("length").length();
    if (t == "cylinder")
      spec.shape = collision::Cylinder{r, l};
    else
      spec.shape = collision::Capsule{r, l};
  } else if (t == "mesh") {
    f.allowOnly({"type", "file", "scale"});
    spec.mesh_file = f.at("file").existingFile();
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
    if (auto s = f.find("scale")) {
      const auto v = s->positiveVec3();
      scale = {v[0], v[1], v[2]};
    }
    try {
      auto mesh = geometry::loadMesh(spec.mesh_file, scale);
      // Surface normals (grasp generation, contact) and volumes need triangles wound outward.
      const auto orientation = geometry::orientMesh(mesh);
      spec.mesh_note = orientation.summary();
      if (orientation.open) {  // checkMesh names an open edge
        spec.mesh_closed = false;
        spec.mesh_note += (spec.mesh_note.empty() ? "" : "; ") + ("not closed: " + geometry::checkMesh(mesh).reason);
      }
      spec.shape = collision::Mesh{std::make_shared<const geometry::TriangleMesh>(std::move(mesh))};
    } catch (const geometry::MeshIOError& e) {
      f.at("file").fail(e.what());
    }
  } else if (t == "ring") {
    spec.shape = collision::makeSplitRing(readRing(f));
  } else if (t == "card") {
    spec.shape = collision::makeHoledPlate(readCard(f));
  } else {
    f.at("type").fail("unknown shape type '" + t + "' (expected box, sphere, cylinder, capsule, mesh, ring or card)");
  }
  return spec;
}

}  // namespace tangle::scene
