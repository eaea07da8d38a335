#include "body_contact.h"

#include <algorithm>
#include <cmath>

namespace socnav::sim {
namespace {

// contacts reach two radii, far less than the social force's 3 m: smaller cells
constexpr double kGridCellM = 1.0;
// how far a body may move within one call's sweeps before the grid misses a pair
constexpr double kSweepSlackM = 0.2;

// `a` loses the part of its velocity that goes along -`out` (into what it touched)
void stop_pressing(AgentState& a, const Vec2& out) {
  const double into = a.velocity.dot(out);
  if (into < 0.0) a.velocity -= into * out;
}

// pushes the movable ones of a and b apart along the line between them until they touch
void separate_pair(AgentState& a, bool a_moves, AgentState& b, bool b_moves) {
  const Vec2 d = b.position - a.position;
  const double dist = d.norm();
  const double overlap = a.radius_m + b.radius_m - dist;
  if (overlap <= 0.0 || !(a_moves || b_moves)) return;
  // two bodies on the same spot part along x, the same way every run
  const Vec2 n = dist > 1e-12 ? Vec2(d / dist) : Vec2(1.0, 0.0);
  const double a_share = !a_moves ? 0.0 : (b_moves ? 0.5 : 1.0);
  a.position -= a_share * overlap * n;
  b.position += (1.0 - a_share) * overlap * n;
  if (a_moves) stop_pressing(a, -n);
  if (b_moves) stop_pressing(b, n);
}

void push_out_of_walls(AgentState& a, const std::vector<Segment>& walls) {
  for (const Segment& w : walls) {
    const Vec2 away = a.position - closest_point(w, a.position);
    const double dist = away.norm();
    if (dist >= a.radius_m || dist < 1e-12) continue;
    const Vec2 out = away / dist;
    a.position += (a.radius_m - dist) * out;
    stop_pressing(a, out);
  }
}

void push_out_of_obstacles(AgentState& a, const ObstacleField& obstacles) {
  if (obstacles.empty()) return;
  const std::optional<SurfacePoint> s = obstacles.nearest_within(a.position, a.radius_m);
  if (!s || s->distance_m >= a.radius_m) return;
  a.position += (a.radius_m - s->distance_m) * s->normal;
  stop_pressing(a, s->normal);
}

}  // namespace

void separate_bodies(std::vector<AgentState>& agents, const std::vector<char>& movable, bool with_robot,
                     const std::vector<Segment>& walls, const ObstacleField& obstacles, const BodyContact& contact,
                     ContactScratch& scratch) {
  if (!contact.enabled) return;
  const std::size_t n = agents.size();
  const bool use_grid = n > kPlainLoopAgents;
  double largest_radius_m = 0.0;
  for (const AgentState& a : agents) largest_radius_m = std::max(largest_radius_m, a.radius_m);
  if (use_grid) {
    scratch.bodies.resize(n);
    for (std::size_t i = 0; i < n; ++i) scratch.bodies[i].position = agents[i].position;
    scratch.grid.build(scratch.bodies, kGridCellM, in_scene);
  }
  for (int sweep = 0; sweep < contact.sweeps; ++sweep) {
    for (std::size_t i = with_robot ? 0 : 1; i < n; ++i) {
      AgentState& a = agents[i];
      if (offstage(a)) continue;
      const auto touch = [&](int j, const Body&) {
        if (std::size_t(j) <= i || offstage(agents[j])) return;
        separate_pair(a, i > 0 && movable[i], agents[j], movable[j]);
      };
      if (use_grid) {
        const Vec2 reach = Vec2::Constant(a.radius_m + largest_radius_m + kSweepSlackM);
        scratch.grid.for_each_in_box(a.position - reach, a.position + reach, touch);
      } else {
        for (std::size_t j = i + 1; j < n; ++j) touch(int(j), Body());
      }
      if (i == 0 || !movable[i]) continue;
      push_out_of_walls(a, walls);
      push_out_of_obstacles(a, obstacles);
    }
  }
}

}  // namespace socnav::sim
