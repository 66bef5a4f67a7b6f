// Benchmark of the grid planner cores (not a test): D* Lite first plan and repairs against A*
// from scratch, and the OMPL planner, on a 500 x 500 map with 15 % obstacles (fixed seed).
// Prints one JSON object (figure name -> number) on stdout. Usage: bench [repeats]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "e2map_planner/astar.hpp"
#include "e2map_planner/dstar_lite.hpp"
#include "e2map_planner/ompl_planner.hpp"

namespace
{
using e2map::AStar;
using e2map::Cell;
using e2map::CellUpdate;
using e2map::costmap::Costmap2D;
namespace costmap = e2map::costmap;
using e2map::DStarLite;
using e2map::OmplPlanner;
using e2map::PlanResult;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// This thread's CPU time [ms]: the planner timings use it, so other processes on the shared
// machine (which preempt this one) do not count; OMPL's plan, bounded by a wall-clock limit,
// is timed in wall time.
double cpuNowMs()
{
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// 500 x 500 at 0.05 m: square obstacles (side 2..10) until 15 % of the cells are lethal, and
// emotion-like cost blobs (cost 40..200, radius 3..15) over the free space; start/goal corners free.
Costmap2D makeMap(unsigned seed)
{
  const int n = 500;
  Costmap2D g(n, n, 0.05, 0.0, 0.0);
  std::mt19937 rng(seed);
  for (int k = 0; k < 300; ++k)
  {
    const int cx = static_cast<int>(rng() % n), cy = static_cast<int>(rng() % n);
    const int r = 3 + static_cast<int>(rng() % 13);
    const uint8_t c = static_cast<uint8_t>(40 + rng() % 161);
    for (int y = std::max(0, cy - r); y <= std::min(n - 1, cy + r); ++y)
    {
      for (int x = std::max(0, cx - r); x <= std::min(n - 1, cx + r); ++x)
      {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
        {
          uint8_t& v = g.data()[g.index(x, y)];
          v = std::max(v, c);
        }
      }
    }
  }
  std::size_t lethal = 0;
  const std::size_t target = static_cast<std::size_t>(0.15 * n * n);
  while (lethal < target)
  {
    const int s = 2 + static_cast<int>(rng() % 9);
    const int x0 = static_cast<int>(rng() % (n - s)), y0 = static_cast<int>(rng() % (n - s));
    for (int y = y0; y < y0 + s && lethal < target; ++y)
    {
      for (int x = x0; x < x0 + s && lethal < target; ++x)
      {
        uint8_t& v = g.data()[g.index(x, y)];
        const bool corner = (x < 12 && y < 12) || (x >= n - 12 && y >= n - 12);
        if (v != costmap::kLethalObstacle && !corner)
        {
          v = costmap::kLethalObstacle;
          ++lethal;
        }
      }
    }
  }
  return g;
}

double astarMs(const Costmap2D& g, const Cell& s, const Cell& t, PlanResult* out = nullptr)
{
  AStar a;
  a.setMap(g);
  const double t0 = cpuNowMs();
  PlanResult r = a.plan(s, t);
  const double ms = cpuNowMs() - t0;
  if (out != nullptr)
  {
    *out = r;
  }
  return ms;
}

void apply(Costmap2D& g, const std::vector<CellUpdate>& ch)
{
  for (const CellUpdate& u : ch)
  {
    g.data()[static_cast<std::size_t>(u.index)] = u.cost;
  }
}

// The setting every measurement shares: the map, start and goal, repeats, and the check that
// D* Lite and A* agree on every cost.
struct Bench
{
  Costmap2D base;
  Cell start;
  Cell goal;
  int repeats;
  bool mismatch = false;
};

// First plans of D* Lite and A* on the base map (CPU ms each); false when there is no path.
bool firstPlans(Bench& b, std::vector<double>& t_d, std::vector<double>& t_a, PlanResult& rd)
{
  PlanResult ra;
  for (int k = 0; k < b.repeats; ++k)
  {
    DStarLite d;
    d.setMap(b.base);
    const double t0 = cpuNowMs();
    rd = d.plan(b.start, b.goal);
    t_d.push_back(cpuNowMs() - t0);
    t_a.push_back(astarMs(b.base, b.start, b.goal, &ra));
  }
  if (!rd.ok() || !ra.ok())
  {
    std::fprintf(stderr, "bench: no path on the benchmark map (%s / %s)\n", rd.message.c_str(), ra.message.c_str());
    return false;
  }
  b.mismatch |= rd.cost_units != ra.cost_units;
  return true;
}

// Local changes within 20 cells of the robot while it drives along the path: A* time over
// D* Lite repair time per change.
std::vector<double> localChanges(Bench& b, std::size_t& repaired)
{
  std::vector<double> local;
  Costmap2D g = b.base;
  DStarLite d;
  d.setMap(g);
  PlanResult r = d.plan(b.start, b.goal);
  std::mt19937 rng(7);
  Cell robot = b.start;
  const int changes = 30 * b.repeats;
  for (int k = 0; k < changes && r.ok(); ++k)
  {
    if (r.path.size() > 10)
    {
      robot = r.path[3];
    }
    const int cx = robot.x + static_cast<int>(rng() % 41) - 20;
    const int cy = robot.y + static_cast<int>(rng() % 41) - 20;
    const int rad = static_cast<int>(rng() % 3);
    const uint8_t value = (rng() % 2) ? costmap::kLethalObstacle : static_cast<uint8_t>(rng() % 200);
    std::vector<CellUpdate> ch;
    for (int y = cy - rad; y <= cy + rad; ++y)
    {
      for (int x = cx - rad; x <= cx + rad; ++x)
      {
        if (g.inside(x, y) && std::max(std::abs(x - robot.x), std::abs(y - robot.y)) > 1)
        {
          ch.push_back(CellUpdate{static_cast<int>(g.index(x, y)), value});
        }
      }
    }
    apply(g, ch);
    const double t0 = cpuNowMs();
    d.updateCells(ch);
    r = d.plan(robot, b.goal);
    const double td = cpuNowMs() - t0;
    repaired += r.repaired ? 1 : 0;
    PlanResult ar;
    const double ta = astarMs(g, robot, b.goal, &ar);
    b.mismatch |= ar.code != r.code || (r.ok() && ar.cost_units != r.cost_units);
    local.push_back(ta / std::max(td, 1e-6));
  }
  return local;
}

// A wide cost increase along part of the path: a band of `radius` cells around the path
// from fraction `from` to `to`, each cell raised by `add` (capped at kMaxNonObstacle).
struct WideCase
{
  const char* name;
  double from, to;
  int radius;
  uint8_t add;
};

// The changes of one wide case on grid g along the path of r0.
std::vector<CellUpdate> wideChanges(const Bench& b, const WideCase& cs, const Costmap2D& g, const PlanResult& r0)
{
  std::vector<uint8_t> mark(g.cells().size(), 0);
  std::vector<CellUpdate> ch;
  const std::size_t i0 = static_cast<std::size_t>(cs.from * (r0.path.size() - 1));
  const std::size_t i1 = static_cast<std::size_t>(cs.to * (r0.path.size() - 1));
  for (std::size_t i = i0; i <= i1; ++i)
  {
    for (int dy = -cs.radius; dy <= cs.radius; ++dy)
    {
      for (int dx = -cs.radius; dx <= cs.radius; ++dx)
      {
        const int x = r0.path[i].x + dx, y = r0.path[i].y + dy;
        if (!g.inside(x, y) || (x == b.start.x && y == b.start.y))
        {
          continue;
        }
        const int idx = static_cast<int>(g.index(x, y));
        const uint8_t v = g.data()[static_cast<std::size_t>(idx)];
        if (mark[static_cast<std::size_t>(idx)] || v >= costmap::kInscribedInflatedObstacle)
        {
          continue;
        }
        mark[static_cast<std::size_t>(idx)] = 1;
        ch.push_back(CellUpdate{idx, static_cast<uint8_t>(std::min<int>(costmap::kMaxNonObstacle, v + cs.add))});
      }
    }
  }
  return ch;
}

// One wide case: median A* time over D* Lite replan time (ratio) and D* Lite from scratch over
// the replan (vs_dstar); repaired tells whether D* Lite repaired its search or fell back to a
// fresh one (first run).
void wideCase(Bench& b, const WideCase& cs, double& ratio, double& vs_dstar, bool& repaired)
{
  std::vector<double> t_rep, t_scr, t_dscr;
  for (int k = 0; k < b.repeats; ++k)
  {
    Costmap2D g = b.base;
    DStarLite d;
    d.setMap(g);
    const PlanResult r0 = d.plan(b.start, b.goal);
    const std::vector<CellUpdate> ch = wideChanges(b, cs, g, r0);
    apply(g, ch);
    const double t0 = cpuNowMs();
    d.updateCells(ch);
    const PlanResult r = d.plan(b.start, b.goal);
    t_rep.push_back(cpuNowMs() - t0);
    PlanResult ar;
    t_scr.push_back(astarMs(g, b.start, b.goal, &ar));
    b.mismatch |= ar.cost_units != r.cost_units;
    DStarLite fresh;
    fresh.setMap(g);
    const double t1 = cpuNowMs();
    fresh.plan(b.start, b.goal);
    t_dscr.push_back(cpuNowMs() - t1);
    if (k == 0)
    {
      repaired = r.repaired;
      std::fprintf(stderr, "bench: wide case %-16s %6zu cells, %s (%s)\n", cs.name, ch.size(),
                   r.repaired ? "repaired" : "from scratch", d.lastScratchReason().c_str());
    }
  }
  ratio = median(t_scr) / std::max(median(t_rep), 1e-6);
  vs_dstar = median(t_dscr) / std::max(median(t_rep), 1e-6);
  std::fprintf(stderr, "bench: wide case %-16s A* %.2f ms, D* Lite %.2f ms, ratio %.2f\n", cs.name, median(t_scr),
               median(t_rep), ratio);
}

// Every wide case; worst_case names the one with the lowest ratio, repaired counts the cases
// D* Lite repaired (the others fell back to a fresh search).
void wideCases(Bench& b, std::vector<double>& wide, std::vector<double>& wide_vs_dstar, std::string& worst_case,
               std::size_t& repaired)
{
  const WideCase cases[] = {{"whole_r3", 0.0, 1.0, 3, 80},         {"whole_r6", 0.0, 1.0, 6, 120},
                            {"start_half", 0.0, 0.5, 4, 100},      {"goal_half", 0.5, 1.0, 4, 100},
                            {"middle", 0.3, 0.7, 5, 150},          {"start_quarter", 0.0, 0.25, 2, 60},
                            {"near_start_band", 0.05, 0.3, 3, 200}};
  double worst = 1e30;
  for (const WideCase& cs : cases)
  {
    double ratio = 0.0, vs_dstar = 0.0;
    bool rep = false;
    wideCase(b, cs, ratio, vs_dstar, rep);
    repaired += rep ? 1 : 0;
    wide_vs_dstar.push_back(vs_dstar);
    if (ratio < worst)
    {
      worst = ratio;
      worst_case = cs.name;
    }
    wide.push_back(ratio);
  }
}

// OMPL RRT* (default time limit) on the same map: wall ms per plan; ompl_ratio = its cost over rd's.
std::vector<double> omplRuns(const Bench& b, const PlanResult& rd, double& ompl_ratio)
{
  std::vector<double> t_o;
  for (int k = 0; k < std::max(1, b.repeats / 2); ++k)
  {
    OmplPlanner o;
    e2map::OmplPlannerConfig oc;
    oc.seed = 42;
    o.setOmplConfig(oc);
    o.setMap(b.base);
    const auto t0 = Clock::now();
    const PlanResult r = o.plan(b.start, b.goal);
    t_o.push_back(msSince(t0));
    if (r.ok())
    {
      ompl_ratio = r.cost / rd.cost;
    }
    else
    {
      std::fprintf(stderr, "bench: OMPL: %s\n", r.message.c_str());
    }
  }
  return t_o;
}

}  // namespace

int main(int argc, char** argv)
{
  Bench b{makeMap(20241), Cell{5, 5}, Cell{494, 494}, argc > 1 ? std::max(1, std::atoi(argv[1])) : 5};
  std::vector<double> t_d, t_a;
  PlanResult rd;
  if (!firstPlans(b, t_d, t_a, rd))
  {
    return 1;
  }
  std::size_t local_repaired = 0;
  const std::vector<double> local = localChanges(b, local_repaired);
  std::vector<double> wide, wide_vs_dstar;
  std::string worst_case;
  std::size_t wide_repaired = 0;
  wideCases(b, wide, wide_vs_dstar, worst_case, wide_repaired);
  double ompl_ratio = 0.0;
  const std::vector<double> t_o = omplRuns(b, rd, ompl_ratio);

  std::fprintf(stderr, "bench: local changes %zu, repaired %zu; worst wide case %s\n", local.size(), local_repaired,
               worst_case.c_str());
  if (b.mismatch)
  {
    std::fprintf(stderr, "bench: D* Lite and A* costs differ\n");
    return 1;
  }
  std::printf("{\n");
  std::printf("  \"dstar_first_plan_ms\": %.3f,\n", median(t_d));
  std::printf("  \"astar_plan_ms\": %.3f,\n", median(t_a));
  std::printf("  \"dstar_replan_speedup_local\": %.2f,\n", median(local));
  std::printf("  \"dstar_wide_cases\": %zu,\n", wide.size());
  std::printf("  \"dstar_wide_repaired\": %zu,\n", wide_repaired);
  std::printf("  \"dstar_wide_fell_back\": %zu,\n", wide.size() - wide_repaired);
  std::printf("  \"dstar_wide_worst_case_vs_astar\": %.3f,\n", *std::min_element(wide.begin(), wide.end()));
  std::printf("  \"dstar_wide_worst_case_vs_dstar_scratch\": %.3f,\n",
              *std::min_element(wide_vs_dstar.begin(), wide_vs_dstar.end()));
  std::printf("  \"ompl_plan_ms\": %.1f,\n", median(t_o));
  std::printf("  \"ompl_cost_over_dstar\": %.3f\n", ompl_ratio);
  std::printf("}\n");
  return 0;
}
