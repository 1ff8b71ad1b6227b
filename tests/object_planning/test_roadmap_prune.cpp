// Pruning a built roadmap to the routes between the problems' ends: which vertices stay.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "tangle/object_planning/RoadmapPrune.h"

using namespace tangle;
using namespace tangle::object_planning;

namespace {

geometry::Pose at(double x, double y) {
  return geometry::makePose(Eigen::Vector3d(x, y, 0), Eigen::Quaterniond::Identity());
}

// A (0) to B (1): a short way through 2, a longer one through 3 and 4; a spur 5 off vertex 2
// and 6 off the spur; a labelled vertex 7 and a vertex 8, both alone.
Roadmap twoWays() {
  Roadmap g(RoadmapProvenance{"", {}, "card", 0.001, 0.01, ""});
  g.addVertex(at(0, 0), "a");
  g.addVertex(at(2, 0), "b");
  g.addVertex(at(1, 0.1));
  g.addVertex(at(0.5, 1));
  g.addVertex(at(1.5, 1));
  g.addVertex(at(1, -0.5));
  g.addVertex(at(1, -1));
  g.addVertex(at(5, 5), "key");
  g.addVertex(at(6, 6));
  for (auto [a, b] :
       std::vector<std::pair<std::size_t, std::size_t>>{{0, 2}, {2, 1}, {0, 3}, {3, 4}, {4, 1}, {2, 5}, {5, 6}})
    g.addEdge(a, b, g.distance(g.vertices()[a].pose, g.vertices()[b].pose));
  return g;
}

std::set<std::string> positions(const Roadmap& g) {  // "x,y" of every vertex: indices change
  std::set<std::string> out;
  for (const auto& v : g.vertices())
    out.insert(std::to_string(v.pose.translation().x()) + "," + std::to_string(v.pose.translation().y()));
  return out;
}

}  // namespace

TEST(RoadmapPrune, KeepsTheShortestRouteAndLabelsOnly) {
  auto g = twoWays();
  const auto r = pruneToRoutes(g, {{0, 1}}, PruneSettings{1, 3.0, 0});
  EXPECT_EQ(r.routes, 1u);
  EXPECT_EQ(r.vertices_before, 9u);
  EXPECT_EQ(g.vertices().size(), 4u);  // a, 2, b and the labelled one
  EXPECT_EQ(g.edges().size(), 2u);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_TRUE(positions(g).contains(std::to_string(1.0) + "," + std::to_string(0.1)));
  EXPECT_TRUE(positions(g).contains(std::to_string(5.0) + "," + std::to_string(5.0)));
  EXPECT_EQ(g.componentSizes().front(), 3u);  // a and b still joined
}

TEST(RoadmapPrune, ASecondRouteAvoidsTheFirstAndHopsAddNeighbours) {
  auto g = twoWays();
  EXPECT_EQ(pruneToRoutes(g, {{0, 1}}, PruneSettings{2, 3.0, 0}).routes, 2u);
  EXPECT_EQ(g.vertices().size(), 6u);  // both ways and the label; not the spur
  auto h = twoWays();
  pruneToRoutes(h, {{0, 1}}, PruneSettings{2, 3.0, 1});
  EXPECT_EQ(h.vertices().size(), 7u);  // the spur's first vertex, one edge from the route; not the second
  // Asking for more routes than differ keeps what there is.
  auto k = twoWays();
  EXPECT_EQ(pruneToRoutes(k, {{0, 1}}, PruneSettings{10, 3.0, 0}).routes, 2u);
}

TEST(RoadmapPrune, UnservedPairsAndBadEnds) {
  auto g = twoWays();
  const auto r = pruneToRoutes(g, {{0, 8}}, PruneSettings{});
  EXPECT_EQ(r.pairs_unserved, 1u);
  EXPECT_EQ(r.routes, 0u);
  EXPECT_EQ(g.vertices().size(), 3u);  // the labels only
  auto h = twoWays();
  EXPECT_THROW(pruneToRoutes(h, {{0, 99}}), std::invalid_argument);
  EXPECT_EQ(h.vertices().size(), 9u);  // untouched
}
