#include "tangle/trajectory/TimeParameterization.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace tangle::trajectory {

namespace {

using Eigen::Index;
using Eigen::VectorXd;

// The quintic in time from (q0, qd0, qdd0) to (q1, qd1, qdd1) over h seconds: c0..c2 from the
// start, c3..c5 from what is left to the end; computed once, evaluated at many times.
struct Quintic {
  const VectorXd &q0, &qd0, &qdd0;
  VectorXd c3, c4, c5;
  Quintic(const VectorXd& q0_, const VectorXd& qd0_, const VectorXd& qdd0_, const VectorXd& q1, const VectorXd& qd1,
          const VectorXd& qdd1, double h)
      : q0(q0_), qd0(qd0_), qdd0(qdd0_) {
    const VectorXd d = q1 - q0 - qd0 * h - 0.5 * qdd0 * h * h, dv = qd1 - qd0 - qdd0 * h, da = qdd1 - qdd0;
    const double h2 = h * h, h3 = h2 * h;
    c3 = (10.0 * d - 4.0 * h * dv + 0.5 * h2 * da) / h3;
    c4 = (-15.0 * d + 7.0 * h * dv - h2 * da) / (h3 * h);
    c5 = (6.0 * d - 3.0 * h * dv + 0.5 * h2 * da) / (h3 * h2);
  }
  // The state `t` seconds after the start, into `x` (its vectors reused).
  void at(double t, JointState& x) const {
    const double t2 = t * t, t3 = t2 * t;
    x.q = q0 + t * qd0 + 0.5 * t2 * qdd0 + t3 * c3 + t3 * t * c4 + t3 * t2 * c5;
    x.qd = qd0 + t * qdd0 + 3.0 * t2 * c3 + 4.0 * t3 * c4 + 5.0 * t3 * t * c5;
    x.qdd = qdd0 + 6.0 * t * c3 + 12.0 * t2 * c4 + 20.0 * t3 * c5;
  }
};

bool samePose(const geometry::Pose& a, const geometry::Pose& b) {
  return a.isApprox(b, 1e-12) || (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < 1e-12;
}

// Slopes at the knots of the shape-preserving piecewise cubic (PCHIP, Fritsch and Carlson)
// through `q` over the knot parameters `s` (strictly increasing), per dimension: the curve
// never leaves the range of the two knots of a piece, so it cannot pass a joint limit the
// knots keep, and where a joint turns back its slope is 0.
std::vector<VectorXd> pchipSlopes(const std::vector<VectorXd>& q, const std::vector<double>& s) {
  const std::size_t n = q.size();
  const Index dims = q.front().size();
  std::vector<VectorXd> m(n, VectorXd::Zero(dims));
  std::vector<double> h(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) h[k] = s[k + 1] - s[k];
  for (Index j = 0; j < dims; ++j) {
    std::vector<double> d(n - 1);
    for (std::size_t k = 0; k + 1 < n; ++k) d[k] = (q[k + 1][j] - q[k][j]) / h[k];
    for (std::size_t k = 1; k + 1 < n; ++k) {
      if (d[k - 1] * d[k] <= 0.0) continue;
      const double w1 = 2.0 * h[k] + h[k - 1], w2 = h[k] + 2.0 * h[k - 1];
      m[k][j] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k]);
    }
    // The ends: the three-point estimate, kept to the shape of the data.
    auto edge = [](double h0, double h1, double d0, double d1) {
      double e = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
      if (e * d0 <= 0.0)
        e = 0.0;
      else if (d0 * d1 < 0.0 && std::abs(e) > 3.0 * std::abs(d0))
        e = 3.0 * d0;
      return e;
    };
    m[0][j] = n > 2 ? edge(h[0], h[1], d[0], d[1]) : d[0];
    m[n - 1][j] = n > 2 ? edge(h[n - 2], h[n - 3], d[n - 2], d[n - 3]) : d[n - 2];
  }
  return m;
}

// The feasible interval of the path acceleration u at squared path speed x: every joint's
// |q' u + q'' x| <= A, and, when `next` is set, 0 <= x + 2 ds u <= next.
struct UInterval {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  [[nodiscard]] bool empty() const { return lo > hi; }
};

struct GridPoint {
  VectorXd d1, d2;   // dq/ds, d2q/ds2
  double x_max = 0;  // the velocity limits' bound on x
};

UInterval uInterval(const GridPoint& g, const VectorXd& amax, double x, double ds, double next) {
  UInterval r;
  for (Index j = 0; j < g.d1.size(); ++j) {
    const double a = g.d1[j], b = g.d2[j] * x, lim = amax[j];
    if (std::abs(a) < 1e-12) {
      if (std::abs(b) > lim) return {1.0, 0.0};
      continue;
    }
    double lo = (-lim - b) / a, hi = (lim - b) / a;
    if (a < 0) std::swap(lo, hi);
    r.lo = std::max(r.lo, lo);
    r.hi = std::min(r.hi, hi);
  }
  if (ds > 0) {
    r.lo = std::max(r.lo, -x / (2.0 * ds));
    r.hi = std::min(r.hi, (next - x) / (2.0 * ds));
  }
  return r;
}

}  // namespace

const char* toString(Timing timing) { return timing == Timing::TimeOptimal ? "time_optimal" : "velocity_only"; }

void TimingSettings::check() const {
  auto scale = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0 || v > 1.0) throw std::invalid_argument(std::string(name) + " must be in (0, 1]");
  };
  scale(velocity_scale, "velocity_scale");
  scale(acceleration_scale, "acceleration_scale");
  scale(limit_margin, "limit_margin");
  if (!std::isfinite(default_acceleration) || default_acceleration <= 0.0)
    throw std::invalid_argument("default_acceleration must be a positive number");
  if (!std::isfinite(max_step) || max_step <= 0.0) throw std::invalid_argument("max_step must be a positive number");
}

JointLimits jointLimits(const robot::RobotModel& model, const TimingSettings& settings) {
  JointLimits l;
  for (const auto& v : model.variables()) {
    l.lower.push_back(v.lower);
    l.upper.push_back(v.upper);
    l.velocity.push_back(v.velocity > 0 ? v.velocity : 1.0);
    l.acceleration.push_back(v.acceleration > 0 ? v.acceleration : settings.default_acceleration);
  }
  return l;
}

void subdivide(std::vector<plan::Waypoint>& ws, double max_step, std::size_t min_pieces) {
  if (ws.size() < 2) return;
  std::vector<plan::Waypoint> out{ws.front()};
  for (std::size_t k = 1; k < ws.size(); ++k) {
    const auto& a = ws[k - 1];
    const auto& b = ws[k];
    const double step = (b.q - a.q).cwiseAbs().maxCoeff();
    std::size_t pieces = 1;
    if (samePose(a.object, b.object) && step > 0) {
      pieces = static_cast<std::size_t>(std::ceil(step / max_step));
      if (ws.size() == 2) pieces = std::max(pieces, min_pieces);
    }
    for (std::size_t p = 1; p < pieces; ++p) {
      plan::Waypoint w = a;
      w.q = a.q + (b.q - a.q) * (static_cast<double>(p) / static_cast<double>(pieces));
      w.qd.resize(0);
      w.qdd.resize(0);
      out.push_back(std::move(w));
    }
    out.push_back(b);
  }
  ws = std::move(out);
}

namespace {

// A segment's curve as timeOptimal builds it: the knots (waypoints without repeats), the
// joints that move and their limits, the path parameter, the grid of slopes and curvatures,
// and then the times, velocities and accelerations at the knots.
struct Curve {
  std::vector<std::size_t> knot, active;
  VectorXd vmax, amax, velocity, acceleration, lower, upper;
  std::vector<VectorXd> q;
  std::vector<double> s;
  std::vector<GridPoint> g;
  std::vector<VectorXd> arriving;  // the second derivative on the piece that arrives at each knot
  std::vector<double> t;
  std::vector<VectorXd> qd, qdd;
};

// The knots, the moving joints with their limits and the path parameter; nothing when fewer
// than three knots or a joint that stays rests outside its limits.
std::optional<Curve> curveThrough(const std::vector<plan::Waypoint>& ws, const JointLimits& limits,
                                  const TimingSettings& settings) {
  Curve c;
  // Knots: the waypoints with repeated states dropped (they become the same time).
  for (std::size_t k = 0; k < ws.size(); ++k)
    if (c.knot.empty() || (ws[k].q - ws[c.knot.back()].q).norm() > 1e-12) c.knot.push_back(k);
  if (c.knot.size() < 3) return std::nullopt;
  const std::size_t n = c.knot.size();
  // Only the joints that move are timed (an arm's segment moves 7 of a robot's joints): one that
  // stays has slope, curvature, velocity and acceleration 0 throughout and bounds nothing, but
  // where it rests outside its limits no timing is right.
  const VectorXd& first = ws[c.knot[0]].q;
  for (Index j = 0; j < first.size(); ++j) {
    const auto jj = static_cast<std::size_t>(j);
    bool moves = false;
    for (std::size_t i = 1; i < n && !moves; ++i) moves = ws[c.knot[i]].q[j] != first[j];
    if (moves)
      c.active.push_back(jj);
    else if (first[j] < limits.lower[jj] || first[j] > limits.upper[jj])
      return std::nullopt;
  }
  const auto dims = static_cast<Index>(c.active.size());
  c.vmax = c.amax = c.velocity = c.acceleration = c.lower = c.upper = VectorXd(dims);
  for (Index j = 0; j < dims; ++j) {
    const std::size_t jj = c.active[static_cast<std::size_t>(j)];
    c.velocity[j] = limits.velocity[jj] * settings.velocity_scale;
    c.acceleration[j] = limits.acceleration[jj] * settings.acceleration_scale;
    c.vmax[j] = c.velocity[j] * settings.limit_margin;
    c.amax[j] = c.acceleration[j] * settings.limit_margin;
    c.lower[j] = limits.lower[jj];
    c.upper[j] = limits.upper[jj];
  }
  c.q.assign(n, VectorXd(dims));
  c.s.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (Index j = 0; j < dims; ++j)
      c.q[i][j] = ws[c.knot[i]].q[static_cast<Index>(c.active[static_cast<std::size_t>(j)])];
    if (i > 0)
      c.s[i] =
          c.s[i - 1] + (ws[c.knot[i]].q - ws[c.knot[i - 1]].q).norm();  // all joints: the same sums to the last bit
  }
  return c;
}

// At each knot the curve's slope, and its second derivative on the piece that leaves it (the
// piece that arrives, at the last knot); the two sides differ, the curve is C1. And the
// largest squared speed the velocity limits allow there.
void gridOf(Curve& c) {
  const std::size_t n = c.knot.size();
  const auto dims = static_cast<Index>(c.active.size());
  const auto slope = pchipSlopes(c.q, c.s);
  auto curvature = [&](std::size_t k, bool leaving) -> VectorXd {
    const std::size_t a = leaving ? k : k - 1;
    const double h = c.s[a + 1] - c.s[a];
    const VectorXd d = (c.q[a + 1] - c.q[a]) / h;
    return leaving ? VectorXd((6.0 * d - 4.0 * slope[a] - 2.0 * slope[a + 1]) / h)
                   : VectorXd((-6.0 * d + 2.0 * slope[a] + 4.0 * slope[a + 1]) / h);
  };
  c.g.assign(n, GridPoint{});
  c.arriving.assign(n, VectorXd());
  for (std::size_t i = 0; i < n; ++i) {
    c.g[i].d1 = slope[i];
    c.g[i].d2 = curvature(i, i + 1 < n);
    c.arriving[i] = i > 0 ? curvature(i, false) : c.g[i].d2;
    double x = std::numeric_limits<double>::infinity();
    for (Index j = 0; j < dims; ++j)
      if (std::abs(c.g[i].d1[j]) > 1e-12) x = std::min(x, std::pow(c.vmax[j] / std::abs(c.g[i].d1[j]), 2));
    // Where every joint turns back at once the curve's slope is 0 and the speed bound comes
    // from the accelerations alone.
    c.g[i].x_max = std::min(x, 1e12);
  }
}

// TOPP-RA's two passes: backward, the largest squared speed at each knot from which the rest
// can still stop at the end; forward, from rest, the largest path acceleration that stays
// controllable. Then the times, velocities and accelerations at the knots. False when no
// speed is controllable somewhere.
bool speedsAlong(Curve& c, double start_time) {
  const std::size_t n = c.knot.size();
  // Every x down to 0 is feasible too: the robot can always stay at rest.
  std::vector<double> reach(n, 0.0);
  for (std::size_t i = n - 1; i-- > 0;) {
    const double ds = c.s[i + 1] - c.s[i];
    auto feasible = [&](double x) { return !uInterval(c.g[i], c.amax, x, ds, reach[i + 1]).empty(); };
    if (!feasible(0.0)) return false;
    double lo = 0.0, hi = c.g[i].x_max;
    if (feasible(hi)) {
      lo = hi;
    } else {
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (feasible(mid) ? lo : hi) = mid;
      }
    }
    reach[i] = lo;
  }
  std::vector<double> x(n, 0.0), u(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double ds = c.s[i + 1] - c.s[i];
    const auto r = uInterval(c.g[i], c.amax, x[i], ds, reach[i + 1]);
    u[i] = r.empty() ? std::min(r.hi, r.lo) : r.hi;
    x[i + 1] = std::clamp(x[i] + 2.0 * ds * u[i], 0.0, reach[i + 1]);
    u[i] = (x[i + 1] - x[i]) / (2.0 * ds);
  }
  {
    const auto r = uInterval(c.g[n - 1], c.amax, 0.0, 0.0, 0.0);
    u[n - 1] = std::clamp(u[n - 2], r.lo, r.hi);
  }
  c.t.assign(n, start_time);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double v = std::sqrt(x[i]) + std::sqrt(x[i + 1]);
    if (!(v > 1e-12)) return false;
    c.t[i + 1] = c.t[i] + 2.0 * (c.s[i + 1] - c.s[i]) / v;
  }
  // At a knot the path acceleration changes (u is constant between knots) and so does the
  // curve's second derivative: a waypoint gets the mean of the accelerations on its two sides.
  c.qd.assign(n, VectorXd());
  c.qdd.assign(n, VectorXd());
  for (std::size_t k = 0; k < n; ++k) {
    c.qd[k] = c.g[k].d1 * std::sqrt(x[k]);
    const VectorXd leave = c.g[k].d1 * u[k] + c.g[k].d2 * x[k];
    const VectorXd arrive = k > 0 ? VectorXd(c.g[k].d1 * u[k - 1] + c.arriving[k] * x[k]) : leave;
    c.qdd[k] = k + 1 < n ? VectorXd(0.5 * (leave + arrive)) : arrive;
  }
  c.qd.front().setZero();
  c.qd.back().setZero();
  return true;
}

// The executed quintics, sampled at 2 x the validator's samples (a superset of its). Where a
// joint rests at a limit, the mean acceleration of the knot where it leaves makes the quintic
// on the resting piece swing past the limit: such a piece gets that joint's accelerations 0 at
// both its knots (it then stays put). The quintics may also pass the velocity and acceleration
// limits where the curve does not: the pass that changes nothing measures by how much, and
// the whole segment is slowed (time scaled by c: velocities / c, accelerations / c^2). False
// when a piece still leaves the limits.
bool fitQuintics(Curve& c, double start_time) {
  const std::size_t n = c.knot.size();
  const auto dims = static_cast<Index>(c.active.size());
  JointState sample;
  auto sampled = [&](std::size_t k, const auto& visit) {
    const double h = c.t[k + 1] - c.t[k];
    if (!(h > 0)) {  // no move at all
      sample = {c.q[k + 1], VectorXd::Zero(c.q[k + 1].size()), VectorXd::Zero(c.q[k + 1].size())};
      visit(sample);
      return;
    }
    const Quintic piece(c.q[k], c.qd[k], c.qdd[k], c.q[k + 1], c.qd[k + 1], c.qdd[k + 1], h);
    for (int i = 0; i <= 64; ++i) {
      piece.at(std::min(h * i / 64.0, h), sample);
      visit(sample);
    }
  };
  double worst_v = 0.0, worst_a = 0.0;
  std::vector<char> past(static_cast<std::size_t>(dims));
  for (int pass = 0;; ++pass) {
    bool outside = false;
    worst_v = worst_a = 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      std::fill(past.begin(), past.end(), 0);
      sampled(k, [&](const JointState& st) {
        for (Index j = 0; j < dims; ++j) {
          if (st.q[j] < c.lower[j] || st.q[j] > c.upper[j]) past[static_cast<std::size_t>(j)] = 1;
          worst_v = std::max(worst_v, std::abs(st.qd[j]) / c.velocity[j]);
          worst_a = std::max(worst_a, std::abs(st.qdd[j]) / c.acceleration[j]);
        }
      });
      for (Index j = 0; j < dims; ++j)
        if (past[static_cast<std::size_t>(j)]) outside = true, c.qdd[k][j] = c.qdd[k + 1][j] = 0.0;
    }
    if (!outside) break;
    if (pass == 2) return false;
  }
  // A margin for the peaks between the samples (their error is of the order 1/64^2).
  const double scale = std::max({1.0, worst_v * 1.001, std::sqrt(worst_a * 1.002)});
  if (scale > 1.0) {
    for (std::size_t k = 0; k < n; ++k) {
      c.t[k] = start_time + (c.t[k] - start_time) * scale;
      c.qd[k] /= scale;
      c.qdd[k] /= scale * scale;
    }
  }
  return true;
}

}  // namespace

bool timeOptimal(std::vector<plan::Waypoint>& ws, double start_time, const JointLimits& limits,
                 const TimingSettings& settings) {
  auto curve = curveThrough(ws, limits, settings);
  if (!curve) return false;
  Curve& c = *curve;
  gridOf(c);
  if (!speedsAlong(c, start_time) || !fitQuintics(c, start_time)) return false;
  // Written back (the joints that stay at rest); a repeated waypoint takes its knot's values.
  const std::size_t n = c.knot.size();
  const auto variables = ws[c.knot[0]].q.size();
  std::size_t i = 0;
  for (std::size_t k = 0; k < ws.size(); ++k) {
    while (i + 1 < n && c.knot[i + 1] <= k) ++i;
    ws[k].time = c.t[i];
    ws[k].qd = VectorXd::Zero(variables);
    ws[k].qdd = VectorXd::Zero(variables);
    for (std::size_t j = 0; j < c.active.size(); ++j) {
      const auto jj = static_cast<Index>(c.active[j]);
      ws[k].qd[jj] = c.qd[i][static_cast<Index>(j)];
      ws[k].qdd[jj] = c.qdd[i][static_cast<Index>(j)];
    }
  }
  return true;
}

JointState stateBetween(const plan::Waypoint& a, const plan::Waypoint& b, double time) {
  const double h = b.time - a.time;
  const double t = std::clamp(time - a.time, 0.0, std::max(h, 0.0));
  if (a.qd.size() == 0 || b.qd.size() == 0 || !(h > 0)) {
    // The straight line at constant speed (an untimed move), or no move at all.
    const double r = h > 0 ? t / h : 1.0;
    return {a.q + r * (b.q - a.q), h > 0 ? VectorXd((b.q - a.q) / h) : VectorXd::Zero(a.q.size()),
            VectorXd::Zero(a.q.size())};
  }
  JointState x;
  Quintic(a.q, a.qd, a.qdd, b.q, b.qd, b.qdd, h).at(t, x);
  return x;
}

JointState stateAt(const plan::Plan& plan, double time) {
  const plan::Waypoint* previous = nullptr;
  for (const auto& s : plan.segments)
    for (const auto& w : s.waypoints) {
      if (previous != nullptr && w.time >= time && w.time > previous->time) return stateBetween(*previous, w, time);
      if (previous == nullptr && w.time >= time) return {w.q, VectorXd::Zero(w.q.size()), VectorXd::Zero(w.q.size())};
      previous = &w;
    }
  if (previous == nullptr) throw std::invalid_argument("stateAt: the plan has no waypoints");
  return {previous->q, VectorXd::Zero(previous->q.size()), VectorXd::Zero(previous->q.size())};
}

void stopAtEachWaypoint(std::vector<plan::Waypoint>& ws, double start_time, const JointLimits& limits,
                        const TimingSettings& settings) {
  // The rest-to-rest quintic q = a + (b - a) (10 r^3 - 15 r^4 + 6 r^5), r = t / T, peaks at
  // 15/8 |b - a| / T in velocity and 10 / sqrt(3) |b - a| / T^2 in acceleration.
  double t = start_time;
  for (std::size_t k = 0; k < ws.size(); ++k) {
    if (k > 0) {
      double T = 0.0;
      for (Index j = 0; j < ws[k].q.size(); ++j) {
        const double d = std::abs(ws[k].q[j] - ws[k - 1].q[j]);
        const auto jj = static_cast<std::size_t>(j);
        const double v = limits.velocity[jj] * settings.velocity_scale * settings.limit_margin;
        const double a = limits.acceleration[jj] * settings.acceleration_scale * settings.limit_margin;
        T = std::max({T, 1.875 * d / v, std::sqrt(10.0 / std::sqrt(3.0) * d / a)});
      }
      t += T;
    }
    ws[k].time = t;
    ws[k].qd = VectorXd::Zero(ws[k].q.size());
    ws[k].qdd = VectorXd::Zero(ws[k].q.size());
  }
}

bool timeSegment(std::vector<plan::Waypoint>& ws, double start_time, const JointLimits& limits,
                 const TimingSettings& settings, bool stop_at_each) {
  auto stopping = ws;
  stopAtEachWaypoint(stopping, start_time, limits, settings);
  if (!stop_at_each) {
    auto curve = ws;
    subdivide(curve, settings.max_step);
    // Kept only when faster: the spline can bend more than the straight moves at a corner, and
    // a knot where its speed bound is ~0 makes a step of 2 ds / sqrt(x), without bound.
    if (timeOptimal(curve, start_time, limits, settings) && curve.back().time <= stopping.back().time) {
      ws = std::move(curve);
      return false;
    }
  }
  ws = std::move(stopping);
  return true;
}

std::set<std::size_t> timePlan(plan::Plan& plan, const robot::RobotModel& model, const TimingSettings& settings,
                               const std::set<std::size_t>& exact) {
  settings.check();
  std::set<std::size_t> stopped;
  const auto limits = jointLimits(model, settings);
  double t = 0.0;
  if (settings.timing == Timing::VelocityOnly) {
    // Positions and times only: a controller given no velocities can only stop at each
    // waypoint, so each move is timed rest to rest within the velocity and acceleration limits.
    for (auto& s : plan.segments) {
      if (s.waypoints.empty()) continue;
      stopAtEachWaypoint(s.waypoints, t, limits, settings);
      t = s.waypoints.back().time;
      for (auto& w : s.waypoints) w.qd.resize(0), w.qdd.resize(0);
    }
    return stopped;
  }
  for (std::size_t i = 0; i < plan.segments.size(); ++i) {
    auto& ws = plan.segments[i].waypoints;
    if (ws.empty()) continue;
    if (timeSegment(ws, t, limits, settings, exact.contains(i)) && ws.size() > 1) stopped.insert(i);
    t = ws.back().time;
  }
  return stopped;
}

}  // namespace tangle::trajectory
