#pragma once
/// \file
/// \brief The stored object roadmap: object poses in the reference frame (a fixture's),
///        validated edges with lengths, and its connected components kept up to date.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "tangle/geometry/Pose.h"

namespace tangle::object_planning {

/// \brief Where a roadmap vertex came from.
enum class VertexSource {
  Unrecorded,  ///< a file written before sources were recorded
  Person,      ///< a key configuration a person placed (a key file, the viewer)
  Grow,        ///< on a path GrowRoadmap's planner found between a person's start and goal
  Builder,     ///< placed by the automatic builder (its problem ends, samples and bridges)
  Detour,      ///< on a detour or bridge a query planned and kept
};

/// \brief The word a roadmap file uses for a source ("person", "grow", "builder", "detour",
///        "unrecorded").
const char* toString(VertexSource source);

/// \brief A roadmap vertex: an object pose in the reference frame.
struct RoadmapVertex {
  geometry::Pose pose = geometry::Pose::Identity();
  std::string label;  ///< the key configuration it came from, if any
  VertexSource source = VertexSource::Unrecorded;
  /// A vertex that belongs to another obstacle's frame than the reference frame (a goal on
  /// the table, the approach above it): that frame's name and the pose in it. A query places
  /// the vertex where that obstacle is in its scene, and checks its edges there. Empty: the
  /// vertex lives in the reference frame.
  std::string frame;
  geometry::Pose local = geometry::Pose::Identity();
};

/// \brief An undirected edge; `length` in the roadmap's metric (metres of point travel).
struct RoadmapEdge {
  std::size_t a = 0;
  std::size_t b = 0;
  double length = 0.0;
};

/// \brief A fixture's pose relative to the reference frame when the roadmap was validated.
struct FixturePose {
  std::string name;
  geometry::Pose pose = geometry::Pose::Identity();
};

/// \brief What the roadmap was validated against.
struct RoadmapProvenance {
  std::string fingerprint;            ///< of the shapes of the fixtures and the object, and the resolution
  std::vector<FixturePose> fixtures;  ///< compared within a tolerance, not hashed
  std::string frame;                  ///< name of the reference frame
  double resolution = 0.0;            ///< motion-check resolution its edges were checked at [m]
  double object_radius = 0.0;         ///< weighs rotation in the metric [m]
  std::string object;                 ///< fingerprint of the object's shape alone (empty in older files)
};

/// \brief An undirected graph of object poses with incremental connected components.
class Roadmap {
 public:
  explicit Roadmap(RoadmapProvenance provenance = {});

  std::size_t addVertex(const geometry::Pose& pose, std::string label = {},
                        VertexSource source = VertexSource::Unrecorded);
  /// \brief Attaches a vertex to an obstacle's frame (RoadmapVertex::frame), `local` its pose
  ///        there; an empty frame detaches it.
  void attach(std::size_t v, std::string frame, const geometry::Pose& local);
  /// \brief Moves a vertex; the lengths of its edges follow.
  void moveVertex(std::size_t v, const geometry::Pose& pose);
  /// \brief Adds the edge (a, b); returns false when it is already there or a == b.
  bool addEdge(std::size_t a, std::size_t b, double length);
  /// \brief Removes the edges for which `drop(edge)` is true; components are recomputed.
  std::size_t removeEdgesIf(const std::function<bool(const RoadmapEdge&)>& drop);
  /// \brief Removes the vertices for which `drop` is true (and their edges); renumbers.
  std::size_t removeVerticesIf(const std::function<bool(std::size_t)>& drop);

  [[nodiscard]] const std::vector<RoadmapVertex>& vertices() const { return vertices_; }
  [[nodiscard]] const std::vector<RoadmapEdge>& edges() const { return edges_; }
  /// \brief (neighbour, edge index) pairs of a vertex.
  [[nodiscard]] const std::vector<std::pair<std::size_t, std::size_t>>& adjacent(std::size_t v) const {
    return adjacency_[v];
  }
  [[nodiscard]] const RoadmapProvenance& provenance() const { return provenance_; }
  void setProvenance(RoadmapProvenance p) { provenance_ = std::move(p); }

  /// \brief Distance of the roadmap's metric: |dt| + object_radius * angle.
  [[nodiscard]] double distance(const geometry::Pose& a, const geometry::Pose& b) const;
  /// \brief Vertices within `radius` of `pose`, nearest first (at most `limit`).
  [[nodiscard]] std::vector<std::size_t> within(const geometry::Pose& pose, double radius,
                                                std::size_t limit = SIZE_MAX) const;

  /// \brief Representative of the vertex's connected component.
  [[nodiscard]] std::size_t component(std::size_t v) const;
  [[nodiscard]] bool sameComponent(std::size_t a, std::size_t b) const { return component(a) == component(b); }
  /// \brief Sizes of the maximal connected components, largest first.
  [[nodiscard]] std::vector<std::size_t> componentSizes() const;
  /// \brief Rebuilds the components from the edges (after loading or removal).
  void recomputeComponents();

 private:
  std::size_t find(std::size_t v) const;
  void join(std::size_t a, std::size_t b);
  RoadmapProvenance provenance_;
  std::vector<RoadmapVertex> vertices_;
  std::vector<RoadmapEdge> edges_;
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> adjacency_;
  std::vector<std::size_t> parent_;  // union-find: halved by join(), flattened by recomputeComponents()
};

/// \brief Current version of the roadmap file format.
inline constexpr int kRoadmapFormatVersion = 1;

/// \brief Writes the roadmap as JSON, atomically (temporary file, fsync, rename).
void saveRoadmap(const Roadmap& roadmap, const std::filesystem::path& file);

/// \brief Reads a roadmap file; a malformed file is a scene::SceneError naming the field.
///        Components are recomputed from the edges (never trusted from the file).
Roadmap loadRoadmap(const std::filesystem::path& file);

}  // namespace tangle::object_planning
