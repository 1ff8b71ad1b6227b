// The viewer's data and server: poses parsed strictly, the scene and a plan's playback shaped
// as the page reads them, the offline report safe to inline, and the API answering bad
// requests with a 4xx and a message while it keeps serving. (The page itself is tested in a
// real browser: web/tests/browser.test.mjs.)
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "../TempDir.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/viewer/PlanQueue.h"
#include "tangle/viewer/ViewerData.h"
#include "tangle/viewer/ViewerServer.h"

// Last: httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen headers included after it.
#include <httplib.h>

using namespace tangle;
using nlohmann::json;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);

std::shared_ptr<const robot::RobotModel> robotModel() {
  static auto m = robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  return m;
}

// A folder with a stand-in for the built viewer.
std::filesystem::path fakeWebDir(const std::string& script) {
  static const test::TempDir folder("tangle_web");  // this process's own, removed at exit
  const auto dir = folder.path();
  std::ofstream(dir / "index.html")
      << "<html><body><p>viewer</p>\n<script src=\"viewer.js\"></script>\n</body></html>\n";
  std::ofstream(dir / "viewer.js") << script;
  return dir;
}

// Two segments: the left arm's first joint turns while the ring rests, then it holds the ring.
plan::Plan twoSegmentPlan(const robot::RobotModel& model) {
  plan::Plan p;
  p.problem = "synthetic";
  p.robot = model.name();
  for (const auto& v : model.variables()) p.variables.push_back(v.name);
  const Eigen::VectorXd q0 = model.withState("home", model.neutral());
  Eigen::VectorXd q1 = q0;
  q1[model.group("left_arm").variables.front()] += 0.5;
  const geometry::Pose ring = geometry::makePose({0.5, 0.2, 1.0}, Eigen::Quaterniond::Identity());
  plan::Segment transit;
  transit.kind = plan::SegmentKind::Transit;
  transit.arm = "left_arm";
  transit.waypoints = {{0.0, q0, ring, {}, {}}, {1.0, q1, ring, {}, {}}};
  plan::Segment grasp;
  grasp.kind = plan::SegmentKind::Grasp;
  grasp.arm = "left_arm";
  grasp.held_by = {{"left_arm", "g"}};
  grasp.waypoints = {{1.0, q1, ring, {}, {}}, {1.5, q1, ring, {}, {}}};
  p.segments = {transit, grasp};
  return p;
}

// What a server serves: `problem`'s scene, the PR2, its grasps and roadmap, and the problem.
viewer::ServerContext contextFor(const scene::Problem& problem) {
  viewer::ServerContext ctx;
  ctx.scene = problem.scene;
  ctx.model = robotModel();
  ctx.grasps = manipulation::loadGraspSet(ctx.scene->object.grasps_file);
  ctx.roadmap = object_planning::loadRoadmap(ctx.scene->roadmap_file);
  ctx.problems.emplace(problem.name, problem);
  return ctx;
}

}  // namespace

TEST(ViewerData, PosesAreSevenFiniteNumbersWithAUnitQuaternion) {
  const geometry::Pose p =
      geometry::makePose({0.1, -0.2, 1.3}, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY())));
  const auto back = viewer::poseFromJson(viewer::poseJson(p), "pose");
  EXPECT_LT((back.translation() - p.translation()).norm(), 1e-5);
  EXPECT_LT(Eigen::AngleAxisd(back.rotation().transpose() * p.rotation()).angle(), 1e-4);
  for (const char* bad : {R"([1, 2, 3])", R"("pose")", R"([0, 0, 0, 1, 0, 0, "x"])", R"([0, 0, 0, 2, 0, 0, 0])",
                          R"([0, 0, 1e999, 1, 0, 0, 0])"}) {
    const json j = json::parse(bad, nullptr, false);
    EXPECT_THROW(viewer::poseFromJson(j, "start"), std::invalid_argument) << bad;
  }
  try {
    viewer::poseFromJson(json::parse("[0, 0, 0, 1, 0, 0]"), "goal");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("goal"), std::string::npos) << "the message names the field";
  }
}

TEST(ViewerData, TheSceneHasEveryObstacleTheObjectAndTheRobotsLinks) {
  const auto scene = scene::loadScene(kSource / "problems/ring_card/scene.yaml");
  const auto model = robotModel();
  const auto j = viewer::sceneJson(*scene, *model, model->neutral());
  ASSERT_EQ(j["obstacles"].size(), scene->obstacles.size());
  bool card = false;
  for (const auto& o : j["obstacles"]) {
    EXPECT_EQ(o["pose"].size(), 7u);
    if (o["name"] == "card") {
      card = true;
      EXPECT_EQ(o["shape"]["type"], "mesh");
      EXPECT_EQ(o["shape"]["positions"].size() % 3, 0u);
      EXPECT_GT(o["shape"]["indices"].size(), 100u);
    }
  }
  EXPECT_TRUE(card);
  EXPECT_EQ(j["object"]["shape"]["type"], "mesh");
  std::size_t with_shapes = 0;
  for (const auto& l : model->links()) with_shapes += !l.collision.empty();
  EXPECT_EQ(j["robot"]["links"].size(), with_shapes);
  EXPECT_TRUE(j["poses"].contains("hooked_a"));
}

TEST(ViewerData, PlaybackSamplesLinksObjectAndHolderEveryStep) {
  const auto model = robotModel();
  const auto plan = twoSegmentPlan(*model);
  const auto j = viewer::playbackJson(plan, *model, 0.1);
  const auto& f = j["frames"];
  ASSERT_EQ(f["time"].size(), 16u) << "0 .. 1.5 s every 0.1 s";
  const std::size_t links = j["links"].size();
  for (const auto& l : f["links"]) EXPECT_EQ(l.size(), 7 * links);
  EXPECT_EQ(f["holder"][0], -1) << "the ring rests during the transit";
  EXPECT_EQ(f["holder"][15], 0);
  EXPECT_EQ(j["arms"][0], "left_arm");
  // A link below the turning joint moves between the first and the tenth frame.
  std::size_t moved = 0;
  for (std::size_t i = 0; i < 7 * links; i += 7)
    moved += std::abs(f["links"][0][i].get<double>() - f["links"][10][i].get<double>()) > 1e-3;
  EXPECT_GT(moved, 0u);
  ASSERT_EQ(j["events"].size(), 1u);
  EXPECT_EQ(j["events"][0]["kind"], "grasp");
  EXPECT_DOUBLE_EQ(j["events"][0]["time"].get<double>(), 1.0);

  // A release is an event only where its arm held the object: the gripper opening at the start
  // (nothing in it) is none; letting go after the grasp is one.
  auto more = plan;
  plan::Segment open_first = plan.segments[0], let_go = plan.segments[1];
  open_first.kind = let_go.kind = plan::SegmentKind::Release;
  open_first.waypoints = {plan.segments[0].waypoints.front(), plan.segments[0].waypoints.front()};
  let_go.held_by.clear();
  let_go.waypoints = {plan.segments[1].waypoints.back(), plan.segments[1].waypoints.back()};
  let_go.waypoints.back().time = 2.0;
  more.segments = {open_first, plan.segments[0], plan.segments[1], let_go};
  const auto e = viewer::playbackJson(more, *model, 0.1)["events"];
  ASSERT_EQ(e.size(), 2u) << e.dump();
  EXPECT_EQ(e[0]["kind"], "grasp");
  EXPECT_EQ(e[1]["kind"], "release");
  EXPECT_DOUBLE_EQ(e[1]["time"].get<double>(), 1.5);

  auto other = plan;
  other.variables.front() = "no_such_joint";
  EXPECT_THROW(viewer::playbackJson(other, *model), std::invalid_argument);
}

// The frame count comes from the plan's times: a plan claiming to last 2000 s or 1e15 s plays
// in at most kMaxPlaybackFrames frames; a negative or infinite time is refused, not allocated.
TEST(ViewerData, PlaybackIsBoundedWhateverThePlanSaysItsTimesAre) {
  const auto model = robotModel();
  for (const double last : {2000.0, 1e15}) {
    auto plan = twoSegmentPlan(*model);
    plan.segments.back().waypoints.back().time = last;
    const auto j = viewer::playbackJson(plan, *model);
    const std::size_t frames = j["frames"]["holder"].size();
    EXPECT_LE(frames, viewer::kMaxPlaybackFrames) << last;
    EXPECT_GT(frames, 1000u) << last;
  }
  auto negative = twoSegmentPlan(*model);
  for (auto& s : negative.segments)
    for (auto& w : s.waypoints) w.time = -5;
  EXPECT_THROW(viewer::playbackJson(negative, *model), std::invalid_argument);
}

TEST(ViewerData, TheOfflineReportInlinesDataAndScriptSafely) {
  const auto dir = fakeWebDir("var s = '</script>'; window.x = 1;");
  const json data = {{"note", "</script><script>alert(1)</script>"}};
  const std::string html = viewer::offlineHtml(data, dir);
  EXPECT_EQ(html.find("src=\"viewer.js\""), std::string::npos) << "the script is inlined";
  EXPECT_NE(html.find("window.TANGLE_DATA = "), std::string::npos);
  // Only the two inline scripts' own closing tags remain.
  std::size_t closing = 0;
  for (std::size_t p = html.find("</script>"); p != std::string::npos; p = html.find("</script>", p + 1)) ++closing;
  EXPECT_EQ(closing, 2u);
  EXPECT_THROW(viewer::offlineHtml(data, dir / "missing"), std::runtime_error);
}

namespace {

// A server of `problem` on a free port, with its roadmap saved into a folder of its own:
// serving from construction, stopped and joined when it goes.
struct Serving {
  Serving(const scene::Problem& problem, viewer::ServerSettings asked)
      : settings(withDefaults(std::move(asked), folder)), server(contextFor(problem), settings) {
    std::string error;
    if (!server.bind(error)) throw std::runtime_error(error);
    thread = std::thread([this] { server.run(); });
  }
  ~Serving() {
    server.stop();
    thread.join();
  }
  Serving(const Serving&) = delete;
  Serving& operator=(const Serving&) = delete;

  static viewer::ServerSettings withDefaults(viewer::ServerSettings s, const test::TempDir& folder) {
    s.port = 0;
    s.web_dir = fakeWebDir("window.x = 1;");
    s.roadmap_file = folder / "roadmap.json";
    return s;
  }
  const test::TempDir folder{"tangle_server"};
  const viewer::ServerSettings settings;
  viewer::ViewerServer server;
  std::thread thread;
};

}  // namespace

TEST(ViewerServer, AnswersBadRequestsWithA4xxAndKeepsServing) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto problem = scene::loadProblem(kSource / "problems/ring_card/takeout.yaml");
  viewer::ServerSettings asked;
  asked.max_body_bytes = 1 << 20;
  Serving serving(problem, asked);
  auto& server = serving.server;
  const auto& settings = serving.settings;
  httplib::Client client("127.0.0.1", server.port());
  client.set_read_timeout(30, 0);
  const httplib::Headers with_token{{"X-Tangle-Token", server.token()}};
  client.set_default_headers(with_token);

  // What no other site's page may do: name another Host (DNS rebinding), come from another
  // Origin, post without the page's token, post anything but JSON, ask for many ranges.
  {
    httplib::Client bare("127.0.0.1", server.port());
    auto session = bare.Get("/api/session");
    ASSERT_TRUE(session);
    EXPECT_EQ(json::parse(session->body)["token"].get<std::string>(), server.token());
    auto rebound = bare.Get("/api/scene", {{"Host", "evil.example:" + std::to_string(server.port())}});
    ASSERT_TRUE(rebound);
    EXPECT_EQ(rebound->status, 403);
    auto other_port = bare.Get("/api/scene", {{"Host", "127.0.0.1:1"}});
    ASSERT_TRUE(other_port);
    EXPECT_EQ(other_port->status, 403);
    auto origin = bare.Post("/api/save", {{"Origin", "http://evil.example"}, {"X-Tangle-Token", server.token()}}, "{}",
                            "application/json");
    ASSERT_TRUE(origin);
    EXPECT_EQ(origin->status, 403);
    auto same_origin = bare.Get("/api/scene", {{"Origin", "http://127.0.0.1:" + std::to_string(server.port())}});
    ASSERT_TRUE(same_origin);
    EXPECT_EQ(same_origin->status, 200);
    auto no_token = bare.Post("/api/save", "{}", "application/json");
    ASSERT_TRUE(no_token);
    EXPECT_EQ(no_token->status, 403);
    auto text = bare.Post("/api/save", with_token, "{}", "text/plain");
    ASSERT_TRUE(text);
    EXPECT_EQ(text->status, 415);
    auto form = bare.Post("/api/save", with_token, "a=1", "application/x-www-form-urlencoded");
    ASSERT_TRUE(form);
    EXPECT_EQ(form->status, 415);
    auto ranges = bare.Get("/", {{"Range", "bytes=0-,0-,0-,0-"}});
    ASSERT_TRUE(ranges);
    EXPECT_EQ(ranges->status, 416);
    auto chunked = bare.Post("/api/check", {{"X-Tangle-Token", server.token()}, {"Transfer-Encoding", "chunked"}},
                             "5\r\n{}   \r\n0\r\n\r\n", "application/json");
    if (chunked) {  // else the connection was closed: also a refusal
      EXPECT_EQ(chunked->status, 411);
    }
    auto put = bare.Put("/api/save", with_token, "{}", "application/json");
    ASSERT_TRUE(put);
    EXPECT_GE(put->status, 400);
  }

  auto index = client.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  auto sceneRes = client.Get("/api/scene");
  ASSERT_TRUE(sceneRes);
  EXPECT_EQ(sceneRes->status, 200);
  EXPECT_TRUE(json::parse(sceneRes->body).contains("robot"));

  const auto hooked = viewer::poseJson(problem.start).dump();
  auto ok = client.Post("/api/check", R"({"pose": )" + hooked + "}", "application/json");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_TRUE(json::parse(ok->body)["valid"].get<bool>()) << ok->body;

  for (const std::string bad : {"{\"pose\": [0.5,", "[1, 2]", "{\"pose\": \"here\"}", "{\"pose\": [1, 2, 3]}"}) {
    auto r = client.Post("/api/check", bad, "application/json");
    ASSERT_TRUE(r) << bad;
    EXPECT_GE(r->status, 400) << bad;
    EXPECT_LT(r->status, 500) << bad;
    EXPECT_TRUE(json::parse(r->body).contains("error")) << r->body;
  }
  auto unknown = client.Post("/api/plan", R"({"problem": "nope"})", "application/json");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  // Every answer forbids framing: no other site's page can overlay the viewer and steer clicks.
  for (const httplib::Response* answer : {&*index, &*sceneRes, &*unknown}) {
    EXPECT_EQ(answer->get_header_value("X-Frame-Options"), "DENY");
    EXPECT_EQ(answer->get_header_value("Content-Security-Policy"), "frame-ancestors 'none'");
  }
  // A plan's numbers are checked before any planning: a seed that would wrap, poses far off.
  const std::string far = viewer::poseJson(geometry::makePose({1e300, 0, 1}, Eigen::Quaterniond::Identity())).dump();
  for (const auto& [body, status, says] :
       {std::tuple{std::string(R"({"problem": "takeout", "seed": -1})"), 422, "seed"},
        std::tuple{std::string(R"({"problem": "takeout", "seed": 1099511627776})"), 422, "seed"},
        std::tuple{std::string(R"({"problem": "takeout", "seed": 1.5})"), 400, "seed"},
        std::tuple{R"({"start": )" + far + R"(, "goal": )" + hooked + "}", 422, "start pose is outside"},
        std::tuple{R"({"start": )" + hooked + R"(, "goal": )" + hooked + R"(, "via": [)" + far + "]}", 422,
                   "via[0] pose is outside"},
        std::tuple{R"({"start": )" + hooked + R"(, "goal": )" + hooked + R"(, "via": 3})", 400, "via"}}) {
    auto r = client.Post("/api/plan", body, "application/json");
    ASSERT_TRUE(r) << body;
    EXPECT_EQ(r->status, status) << body << " -> " << r->body;
    EXPECT_NE(json::parse(r->body)["error"].get<std::string>().find(says), std::string::npos) << r->body;
  }
  auto huge = client.Post("/api/check", std::string(2 << 20, 'x'), "application/json");
  if (huge) {  // else the connection was closed mid-upload, also a refusal
    EXPECT_EQ(huge->status, 413);
  }
  auto traversal = client.Get("/../../../../etc/passwd");
  ASSERT_TRUE(traversal);
  EXPECT_GE(traversal->status, 400);
  EXPECT_EQ(traversal->body.find("root:"), std::string::npos);

  // The joint sliders' forward kinematics: one finite value per variable within its limits.
  const auto variables = json::parse(sceneRes->body)["robot"]["variables"];
  ASSERT_GT(variables.size(), 0u);
  json q = json::array();
  for (const auto& v : variables) q.push_back(v["value"]);
  auto fk = client.Post("/api/fk", json{{"q", q}}.dump(), "application/json");
  ASSERT_TRUE(fk);
  EXPECT_EQ(fk->status, 200) << fk->body;
  EXPECT_FALSE(json::parse(fk->body)["links"].empty());
  json short_q = q, far_q = q;
  short_q.erase(short_q.size() - 1);
  std::size_t limited = 0;
  while (limited < variables.size() && variables[limited]["upper"].is_null()) ++limited;
  ASSERT_LT(limited, variables.size());
  far_q[limited] = variables[limited]["upper"].get<double>() + 1.0;
  for (const auto& [body, status] :
       {std::pair{json{{"q", short_q}}.dump(), 400}, std::pair{json{{"q", far_q}}.dump(), 422},
        std::pair{std::string(R"({"q": "all"})"), 400}, std::pair{R"({"q": [)" + std::string("1e999") + "]}", 400}}) {
    auto r = client.Post("/api/fk", body, "application/json");
    ASSERT_TRUE(r) << body;
    EXPECT_EQ(r->status, status) << body << " -> " << r->body;
    EXPECT_TRUE(json::parse(r->body).contains("error")) << r->body;
  }
  // Deleting a vertex that is not there, or undoing with nothing done, is refused; deleting one
  // and undoing it gives the roadmap back.
  const auto before = json::parse(client.Get("/api/roadmap")->body)["vertices"].size();
  auto nothing = client.Post("/api/roadmap/undo", "{}", "application/json");
  ASSERT_TRUE(nothing);
  EXPECT_EQ(nothing->status, 409) << nothing->body;
  for (const std::string& body : {json{{"vertex", before}}.dump(), std::string(R"({"vertex": -1})"),
                                  std::string(R"({"vertex": "a"})"), std::string("{}")}) {
    auto r = client.Post("/api/roadmap/delete", body, "application/json");
    ASSERT_TRUE(r) << body;
    EXPECT_GE(r->status, 400) << body;
    EXPECT_LT(r->status, 500) << body;
  }
  auto deleted = client.Post("/api/roadmap/delete", R"({"vertex": 0})", "application/json");
  ASSERT_TRUE(deleted);
  EXPECT_EQ(deleted->status, 200) << deleted->body;
  EXPECT_EQ(json::parse(deleted->body)["roadmap"]["vertices"].size(), before - 1);
  EXPECT_TRUE(server.unsavedChanges());
  auto undone = client.Post("/api/roadmap/undo", "{}", "application/json");
  ASSERT_TRUE(undone);
  EXPECT_EQ(json::parse(undone->body)["roadmap"]["vertices"].size(), before);
  EXPECT_FALSE(server.unsavedChanges());
  // No plan runs: progress says so, and Cancel has nothing to cancel.
  auto progress = client.Get("/api/plan/progress");
  ASSERT_TRUE(progress);
  EXPECT_FALSE(json::parse(progress->body)["running"].get<bool>());
  auto cancel = client.Post("/api/plan/cancel", "{}", "application/json");
  ASSERT_TRUE(cancel);
  EXPECT_FALSE(json::parse(cancel->body)["cancelled"].get<bool>());

  // Save writes the roadmap (atomically) where the server was told.
  auto saved = client.Post("/api/save", "{}", "application/json");
  ASSERT_TRUE(saved);
  EXPECT_EQ(saved->status, 200) << saved->body;
  EXPECT_EQ(object_planning::loadRoadmap(settings.roadmap_file).vertices().size(),
            json::parse(saved->body)["vertices"].get<std::size_t>());

  // 1,000 bad requests from 8 clients at once while another asks good questions: every bad one
  // gets a 4xx, every good one a 200.
  std::atomic<int> bad_4xx{0}, good_200{0}, good_asked{0};
  std::atomic<bool> flooding{true};
  std::vector<std::thread> clients;
  for (int t = 0; t < 8; ++t)
    clients.emplace_back([&, t] {
      httplib::Client c("127.0.0.1", server.port());
      c.set_default_headers(with_token);
      for (int i = 0; i < 125; ++i) {
        auto r = (i + t) % 3 == 0   ? c.Post("/api/check", "{\"pose\": [", "application/json")
                 : (i + t) % 3 == 1 ? c.Post("/api/grow", "[]", "application/json")
                                    : c.Get("/../secret");
        if (r && r->status >= 400 && r->status < 500) ++bad_4xx;
      }
    });
  std::thread good([&] {
    httplib::Client c("127.0.0.1", server.port());
    c.set_default_headers(with_token);
    while (flooding) {
      ++good_asked;
      if (auto r = c.Post("/api/check", R"({"pose": )" + hooked + "}", "application/json"); r && r->status == 200)
        ++good_200;
    }
  });
  for (auto& c : clients) c.join();
  flooding = false;
  good.join();
  EXPECT_EQ(bad_4xx.load(), 1000);
  EXPECT_GT(good_asked.load(), 0);
  EXPECT_EQ(good_200.load(), good_asked.load());

  auto still = client.Get("/api/roadmap");
  ASSERT_TRUE(still);
  EXPECT_EQ(still->status, 200);
}

TEST(PlanQueue, OnePlansAndMaxWaitingWaitAnyMoreAreRefused) {
  viewer::PlanQueue queue(2);
  auto running = queue.admit();
  auto first = queue.admit();
  auto second = queue.admit();
  EXPECT_TRUE(running && first && second);
  EXPECT_FALSE(queue.admit().has_value());
  EXPECT_EQ(queue.inQueue(), 3);
  running.reset();  // the running plan ends: one more may wait
  EXPECT_EQ(queue.inQueue(), 2);
  auto third = queue.admit();
  EXPECT_TRUE(third.has_value());
  EXPECT_FALSE(queue.admit().has_value());
  viewer::PlanQueue none_waiting(0);
  auto only = none_waiting.admit();
  EXPECT_TRUE(only.has_value());
  EXPECT_FALSE(none_waiting.admit().has_value());
}

TEST(ViewerServer, PlansQueueWithABoundAndCheapRequestsAreAnsweredMeanwhile) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto problem = scene::loadProblem(kSource / "problems/ring_card/change_hole.yaml");
  problem.time_limit = 600;  // bounded by work, not time (a sanitizer build is 10x slower)
  viewer::ServerSettings asked;
  asked.plan_time_limit = 600;
  asked.max_queued_plans = 1;
  Serving serving(problem, asked);
  auto& server = serving.server;
  const httplib::Headers with_token{{"X-Tangle-Token", server.token()}};

  // Six plans asked at once: one runs, one waits, the others are told 503 at once; every
  // answer is one of those two.
  constexpr int kPlans = 6;
  std::atomic<int> planned{0}, busy{0}, other{0};
  std::vector<std::thread> planners;
  for (int i = 0; i < kPlans; ++i)
    planners.emplace_back([&] {
      httplib::Client c("127.0.0.1", server.port());
      c.set_read_timeout(1800, 0);
      c.set_default_headers(with_token);
      auto r = c.Post("/api/plan", R"({"problem": "change_hole", "seed": 1})", "application/json");
      if (r && r->status == 200 && json::parse(r->body)["status"] == "success")
        ++planned;
      else if (r && r->status == 503)
        ++busy;
      else
        ++other;
    });
  // Meanwhile the scene and a collision check are answered, before the plans are done.
  int scene_status = 0, check_status = 0, planned_before = -1;
  {
    while (busy.load() == 0 && planned.load() + other.load() < kPlans)
      std::this_thread::yield();  // the queue is full now
    httplib::Client c("127.0.0.1", server.port());
    c.set_default_headers(with_token);
    auto scene_answer = c.Get("/api/scene");
    auto check =
        c.Post("/api/check", R"({"pose": )" + viewer::poseJson(problem.start).dump() + "}", "application/json");
    planned_before = planned.load();
    scene_status = scene_answer ? scene_answer->status : -1;
    check_status = check ? check->status : -1;
  }
  for (auto& t : planners) t.join();
  EXPECT_EQ(other.load(), 0);
  EXPECT_GE(busy.load(), 1);
  EXPECT_LE(planned.load(), kPlans - busy.load());
  EXPECT_GE(planned.load(), 1);
  EXPECT_EQ(scene_status, 200);
  EXPECT_EQ(check_status, 200);
  EXPECT_LT(planned_before, planned.load()) << "the scene was answered only after every accepted plan was done";
}

TEST(ViewerServer, APlanBetweenThePagesPosesPassesNoProblemsViaPoses) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto problem = scene::loadProblem(kSource / "problems/ring_card/center_hook.yaml");
  ASSERT_FALSE(problem.via.empty());  // CenterHook passes a via pose: the first (template) problem
  Serving serving(problem, {});
  auto& server = serving.server;
  httplib::Client client("127.0.0.1", server.port());
  client.set_read_timeout(600, 0);
  client.set_default_headers({{"X-Tangle-Token", server.token()}});
  // Start and goal one pose: with no via the object needs no path at all.
  const auto here = viewer::poseJson(problem.start).dump();
  auto r = client.Post("/api/plan", R"({"start": )" + here + R"(, "goal": )" + here + "}", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const auto answer = json::parse(r->body);
  EXPECT_EQ(answer["reason"].get<std::string>().find("via"), std::string::npos) << answer["reason"];
  EXPECT_EQ(answer["explain"].get<std::string>().find("leg 2"), std::string::npos) << answer["explain"];
  if (answer.contains("plan")) {
    const auto plan = plan::planFromJson(answer["plan"], "the answer");
    for (const auto& s : plan.segments)
      for (const auto& w : s.waypoints)
        EXPECT_LT((w.object.translation() - problem.start.translation()).norm(), 1e-6) << "the object moved";
  }
}
