#include "tangle/object_planning/GrowRoadmap.h"

#include <chrono>
#include <set>
#include <stdexcept>

#include "tangle/object_planning/Planners.h"
#include "tangle/util/Format.h"

namespace tangle::object_planning {

std::vector<std::size_t> linkableVertices(const Roadmap& roadmap, ObjectSpace& space, const geometry::Pose& pose,
                                          double radius, std::size_t limit) {
  std::vector<std::size_t> out;
  for (std::size_t v : roadmap.within(pose, radius, limit))
    if (space.checkMotion(pose, roadmap.vertices()[v].pose).valid) out.push_back(v);
  return out;
}

std::size_t connectVertex(Roadmap& roadmap, ObjectSpace& space, std::size_t vertex, double radius, std::size_t limit) {
  const geometry::Pose pose = roadmap.vertices()[vertex].pose;
  std::size_t added = 0;
  for (std::size_t v : roadmap.within(pose, radius, limit + 1)) {
    if (v == vertex) continue;
    if (space.checkMotion(pose, roadmap.vertices()[v].pose).valid)
      added += roadmap.addEdge(vertex, v, roadmap.distance(pose, roadmap.vertices()[v].pose));
  }
  return added;
}

GrowReport growRoadmap(Roadmap& roadmap, ObjectSpace& space, const geometry::Pose& start, const geometry::Pose& goal,
                       const GrowSettings& settings, const std::string& start_label, const std::string& goal_label,
                       bool keep) {
  const auto t0 = std::chrono::steady_clock::now();
  GrowReport report;
  auto finish = [&] {
    report.components = roadmap.componentSizes();
    report.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return report;
  };
  if (!space.isValid(start))
    throw std::invalid_argument("GrowRoadmap: start '" + start_label + "' is in collision with " +
                                space.contactAt(start));
  if (!space.isValid(goal))
    throw std::invalid_argument("GrowRoadmap: goal '" + goal_label + "' is in collision with " + space.contactAt(goal));

  // startNear, goalNear: the neighbours within r that a valid straight motion links.
  const auto start_near = linkableVertices(roadmap, space, start, settings.radius, settings.max_neighbors);
  const auto goal_near = linkableVertices(roadmap, space, goal, settings.radius, settings.max_neighbors);
  std::set<std::size_t> components;
  for (auto v : start_near) components.insert(roadmap.component(v));
  for (auto v : goal_near) components.insert(roadmap.component(v));
  // The paper's text: a pair that links to one component is not interesting. (Algorithm 1
  // as printed would also drop a pair whose start links to nothing; we keep such pairs.)
  if (!keep && !start_near.empty() && !goal_near.empty() && components.size() == 1) {
    report.connected = true;
    report.note = "discarded: start and goal already link to one connected component";
    return finish();
  }

  report.added = true;
  const std::size_t before_edges = roadmap.edges().size(), before_vertices = roadmap.vertices().size();
  const std::size_t vs = roadmap.addVertex(start, start_label, VertexSource::Person);
  const std::size_t vg = roadmap.addVertex(goal, goal_label, VertexSource::Person);
  report.start_vertex = vs;
  report.goal_vertex = vg;
  for (auto q : start_near) roadmap.addEdge(vs, q, roadmap.distance(start, roadmap.vertices()[q].pose));
  for (auto q : goal_near) roadmap.addEdge(q, vg, roadmap.distance(goal, roadmap.vertices()[q].pose));
  if (!roadmap.sameComponent(vs, vg) && space.checkMotion(start, goal).valid)
    roadmap.addEdge(vs, vg, roadmap.distance(start, goal));

  if (!roadmap.sameComponent(vs, vg)) {
    // RunPlanner: bounded time from start to goal; keep what it finds, linked to its neighbours.
    report.planner_ran = true;
    const auto found = planSingleQuery(space, settings.planner, start, goal, settings.planner_time, settings.simplify);
    report.planner_solved = found.solved;
    if (found.solved) {
      std::size_t previous = vs;
      for (std::size_t i = 1; i + 1 < found.path.size(); ++i) {
        const std::size_t v = roadmap.addVertex(found.path[i], {}, VertexSource::Grow);
        roadmap.addEdge(previous, v, roadmap.distance(roadmap.vertices()[previous].pose, found.path[i]));
        previous = v;
      }
      roadmap.addEdge(previous, vg, roadmap.distance(roadmap.vertices()[previous].pose, goal));
      for (std::size_t v = before_vertices + 2; v < roadmap.vertices().size(); ++v)
        connectVertex(roadmap, space, v, settings.radius, settings.max_neighbors);
      report.note = "planner linked start and goal with " + std::to_string(found.path.size() - 2) + " new vertices";
    } else {
      report.note = util::format("planner found no path in %.1f s; start and goal kept", settings.planner_time);
    }
  } else {
    report.note = "linked through the roadmap";
  }
  report.connected = roadmap.sameComponent(vs, vg);
  report.vertices_added = roadmap.vertices().size() - before_vertices;
  report.edges_added = roadmap.edges().size() - before_edges;
  return finish();
}

RevalidateReport revalidate(Roadmap& roadmap, ObjectSpace& space, const scene::Scene& scene) {
  RevalidateReport report;
  std::vector<bool> bad_vertex(roadmap.vertices().size());
  for (std::size_t v = 0; v < roadmap.vertices().size(); ++v)
    bad_vertex[v] = !space.isValid(roadmap.vertices()[v].pose);
  report.edges_dropped = roadmap.removeEdgesIf([&](const RoadmapEdge& e) {
    return bad_vertex[e.a] || bad_vertex[e.b] ||
           !space.checkMotion(roadmap.vertices()[e.a].pose, roadmap.vertices()[e.b].pose).valid;
  });
  report.vertices_dropped = roadmap.removeVerticesIf([&](std::size_t v) { return bad_vertex[v]; });
  roadmap.setProvenance(provenanceFor(space, scene));
  return report;
}

RoadmapProvenance provenanceFor(ObjectSpace& space, const scene::Scene& scene) {
  return {geometryFingerprint(scene, space.settings().resolution),
          fixturePoses(scene),
          scene.reference_frame,
          space.settings().resolution,
          space.objectRadius(),
          objectFingerprint(scene)};
}

}  // namespace tangle::object_planning
