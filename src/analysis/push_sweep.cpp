#include "cpwalk/analysis/push_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <thread>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

Vec2 SweepCell::direction() const {
  const double a = direction_deg * std::numbers::pi / 180.0;
  return {std::cos(a), std::sin(a)};
}

std::string_view to_string(CellStatus s) {
  switch (s) {
    case CellStatus::kOk:
      return "ok";
    case CellStatus::kBaselineFell:
      return "baseline_fell";
    case CellStatus::kAboveMax:
      return "above_max";
    case CellStatus::kNoSingleSupport:
      return "no_single_support";
    case CellStatus::kBaselineOffSpeed:
      return "baseline_off_speed";
  }
  return "unknown";
}

std::vector<SweepCell> sweep_grid(const PushSweepSettings& s) {
  s.validate();
  const double T = s.base.controller.step_duration;
  std::vector<SweepCell> cells;
  for (int d = 0; d < s.directions; ++d) {
    for (int p = 0; p < s.phases; ++p) {
      SweepCell c;
      c.direction_index = d;
      c.phase_index = p;
      c.direction_deg = 360.0 * d / s.directions;
      c.phase = (p + 0.5) / s.phases;
      c.vx = s.command_vx();
      // Push times land on whole milliseconds (the ideal robot integrates at 1 kHz).
      c.push_time =
          std::round(1000.0 * (s.base.start_stepping + (s.push_step + c.phase) * T)) / 1000.0;
      c.push_duration = s.push_duration;
      c.duration_s = c.push_time + s.push_duration + s.settle_time;
      cells.push_back(c);
    }
  }
  return cells;
}

std::string sweep_mode(const PushSweepSettings& s) {
  return std::string(s.walking ? "walking" : "stepping") +
         (s.recovery_time > 0.0 ? "_campaign" : "");
}

Scenario cell_scenario(const PushSweepSettings& s, const SweepCell& cell, double impulse) {
  Scenario sc = s.base;
  char name[96];
  std::snprintf(name, sizeof name, "sweep_%s_dir%03.0f_phase%.3f_%.2fNs",
                s.walking ? "walking" : "stepping", cell.direction_deg, cell.phase, impulse);
  sc.name = name;
  sc.duration = cell.duration_s;
  sc.commands = {CommandSegment{0.0, cell.vx, cell.vy, cell.wz}};
  sc.pushes.clear();
  if (impulse != 0.0) {
    const Vec2 u = cell.direction();
    Push p;
    p.t = cell.push_time;
    p.impulse = {impulse * u.x(), impulse * u.y(), 0.0};
    p.duration = cell.push_duration;
    sc.pushes.push_back(p);
  }
  return sc;
}

namespace {

/// N: a sole carrying more than this supports the robot (the full robot log's `support` column).
constexpr double kLoadedSoleForce = 1.0;

/// The last row of the log that starts at or before `t` (column `it` holds the row's time).
std::size_t row_at(const RunLog& log, int it, double t) {
  const std::size_t nc = log.columns.size(), rows = log.rows();
  std::size_t k = 0;
  while (k + 1 < rows && log.data[(k + 1) * nc + it] <= t + 1e-12) ++k;
  return k;
}

/// The state at t from the row's planned support and state (the ideal robot's rows hold the
/// state at the cycle's start, exactly).
LoggedState planned_state_at(const RunLog& log, double t, double omega) {
  LoggedState out;
  // The full robot logs the measured contact state in `support` (both feet once the swing foot
  // touches down early) and the controller's plan in `planned_support`: the stance foot is the
  // plan's.
  const int iplan = log.column_index("planned_support");
  const int it = log.column_index("t"), isup = iplan >= 0 ? iplan : log.column_index("support"),
            iph = log.column_index("phase"), icx = log.column_index("cp_x"),
            icy = log.column_index("cp_y"), izx = log.column_index("zmp_x"),
            izy = log.column_index("zmp_y"), ilx = log.column_index("lfoot_x"),
            ily = log.column_index("lfoot_y"), ilw = log.column_index("lfoot_yaw"),
            irx = log.column_index("rfoot_x"), iry = log.column_index("rfoot_y"),
            irw = log.column_index("rfoot_yaw");
  for (int i : {it, isup, iph, icx, icy, izx, izy, ilx, ily, ilw, irx, iry, irw})
    if (i < 0) return out;
  if (log.rows() == 0) return out;
  const double* row = &log.data[row_at(log, it, t) * log.columns.size()];
  const double step_duration = log.step_duration;
  const int support = static_cast<int>(std::lround(row[isup]));
  if (support != 0 && support != 1) return out;
  const double dt = t - row[it];
  const Vec2 p{row[izx], row[izy]};
  const Vec2 xi{row[icx], row[icy]};
  out.state.cp = p + (xi - p) * std::exp(omega * dt);
  out.state.stance_left = support == 0;
  out.state.stance = out.state.stance_left ? Pose2{row[ilx], row[ily], row[ilw]}
                                           : Pose2{row[irx], row[iry], row[irw]};
  out.state.time_left = (1.0 - row[iph]) * step_duration - dt;
  // The controller's swing-foot reference at the row (both plants log it): the swing foot's reach.
  const int isx = log.column_index("swing_x"), isy = log.column_index("swing_y");
  if (isx >= 0 && isy >= 0 && std::isfinite(row[isx]) && std::isfinite(row[isy])) {
    out.state.swing_known = true;
    out.state.swing = {row[isx], row[isy]};
    out.state.swing_age = std::max(0.0, dt);
  }
  out.ok = out.state.time_left > 0.0;
  return out;
}

/// The full robot's log (true_cp_*, lsole_*, the soles' forces: its physical columns hold the
/// state at the cycle's end): the true state at t and the supports the measured contact allows
/// (docs/sweep.md, "The state and the support at the push").
void measured_state_at(const RunLog& log, double t, double omega, LoggedState& out) {
  int c[12];
  const char* names[12] = {"t",        "true_cp_x", "true_cp_y", "lfoot_fz",
                           "rfoot_fz", "lsole_x",   "lsole_y",   "rsole_x",
                           "rsole_y",  "lfoot_x",   "lfoot_y",   "lfoot_yaw"};
  for (int i = 0; i < 12; ++i)
    if ((c[i] = log.column_index(names[i])) < 0) return;
  const int irx = log.column_index("rfoot_x"), iry = log.column_index("rfoot_y"),
            irw = log.column_index("rfoot_yaw");
  const std::size_t k = row_at(log, c[0], t);
  const double T = log.sampling_time;
  if (irx < 0 || iry < 0 || irw < 0 || k == 0 || !(T > 0.0)) return;
  const std::size_t nc = log.columns.size();
  const double *a = &log.data[(k - 1) * nc], *b = &log.data[k * nc];  // states at t_k, t_k + T
  const double dt = t - b[c[0]];
  // ξ between the true states at both ends of the cycle, along the LIPM's exponential with the
  // constant ZMP that joins them (exact on a LIPM).
  const Vec2 xa{a[c[1]], a[c[2]]}, xb{b[c[1]], b[c[2]]};
  const double g = std::exp(omega * T);
  const Vec2 p = (xb - xa * g) / (1.0 - g);
  out.state.cp = p + (xa - p) * std::exp(omega * dt);
  const auto loaded = [&](const double* r, bool left) {
    return r[left ? c[3] : c[4]] > kLoadedSoleForce;
  };
  const auto sole = [&](const double* r, bool left) {
    return left ? Vec2(r[c[5]], r[c[6]]) : Vec2(r[c[7]], r[c[8]]);
  };
  const auto pose = [&](const double* r, bool left) {
    return left ? Pose2{r[c[9]], r[c[10]], r[c[11]]} : Pose2{r[irx], r[iry], r[irw]};
  };
  // A sole may carry load at t when it does at either end, or at a physics step in between (its
  // ground pose, updated whenever it is loaded, moved).
  const auto may_carry = [&](bool left) {
    const Pose2 pa = pose(a, left), pb = pose(b, left);
    return loaded(a, left) || loaded(b, left) || pa.x != pb.x || pa.y != pb.y || pa.yaw != pb.yaw;
  };
  const bool sl = out.state.stance_left;
  out.state.swing_known = true;
  out.state.swing = sole(a, !sl);  // the true swing sole at t_k
  out.state.swing_age = std::max(0.0, dt);
  if (may_carry(sl)) out.supports.push_back(out.state);
  if (may_carry(!sl)) {
    // The previous stance foot still carries load: it may be the support at the push, the planned
    // stance foot the swing foot of the current step.
    PushState other = out.state;
    other.stance_left = !sl;
    other.stance = pose(loaded(a, !sl) ? a : b, !sl);
    other.swing = sole(a, sl);
    // The planned stance foot in the air: its late touch-down is the current step, with the
    // planned step's window (it has been in the air longer: an upper bound). Down already: it
    // may lift again, a new step from the push.
    other.time_left = loaded(a, sl) ? log.step_duration : out.state.time_left;
    out.supports.push_back(other);
  }
}

}  // namespace

LoggedState state_at(const RunLog& log, double t, double omega) {
  LoggedState out = planned_state_at(log, t, omega);
  if (out.ok) measured_state_at(log, t, omega, out);
  return out;
}

BisectionResult bisect_threshold(const std::function<bool(double)>& survives, double lo, double hi,
                                 double tolerance) {
  require_positive("tolerance", tolerance);
  require_finite("lo", lo);
  require_finite("hi", hi);
  if (hi < lo) fail_field("hi", format_number(hi), ">= lo (" + format_number(lo) + ")");
  BisectionResult r;
  r.survived = lo;
  r.fell = hi;
  ++r.evaluations;
  if (survives(hi)) {
    r.survived = hi;
    r.above_max = true;
    return r;
  }
  while (r.fell - r.survived > tolerance) {
    const double mid = 0.5 * (r.survived + r.fell);
    ++r.evaluations;
    if (survives(mid))
      r.survived = mid;
    else
      r.fell = mid;
  }
  return r;
}

WindowVelocity window_velocity(const RunLog& log, double t_end, double window) {
  WindowVelocity out;
  const int it = log.column_index("t"), ix = log.column_index("com_x"),
            iy = log.column_index("com_y"), iw = log.column_index("yaw");
  const std::size_t nc = log.columns.size(), rows = log.rows();
  if (it < 0 || ix < 0 || iy < 0 || iw < 0 || rows == 0) return out;
  auto at = [&](std::size_t k, int c) { return log.data[k * nc + c]; };
  auto last_row_at_or_before = [&](double t) {
    std::size_t k = 0;
    while (k + 1 < rows && at(k + 1, it) <= t + 1e-9) ++k;
    return k;
  };
  const std::size_t k1 = last_row_at_or_before(t_end);
  // The last row starts the last whole cycle: a run ends up to two cycles after it.
  const double spacing = rows > 1 ? at(1, it) - at(0, it) : 0.0;
  if (at(k1, it) < t_end - 2.0 * spacing - 1e-9) return out;  // the log ends before t_end
  const std::size_t k0 = last_row_at_or_before(at(k1, it) - window);
  const double dt = at(k1, it) - at(k0, it);
  if (dt < window - 1e-9) return out;
  const double yaw0 = at(k0, iw);
  const double yaw = yaw0 + 0.5 * std::remainder(at(k1, iw) - yaw0, 2.0 * std::numbers::pi);
  const Vec2 world{(at(k1, ix) - at(k0, ix)) / dt, (at(k1, iy) - at(k0, iy)) / dt};
  out.velocity = {std::cos(yaw) * world.x() + std::sin(yaw) * world.y(),
                  -std::sin(yaw) * world.x() + std::cos(yaw) * world.y()};
  out.ok = true;
  return out;
}

bool walks_at_command(const PushSweepSettings& s, const SweepCell& cell, const RunLog& log) {
  if (s.recovery_time <= 0.0) return true;
  const double t_end = cell.push_time + cell.push_duration + s.recovery_time;
  const WindowVelocity v = window_velocity(log, t_end, 2.0 * s.base.controller.step_duration);
  return v.ok && std::abs(v.velocity.x() - cell.vx) <= s.speed_tolerance &&
         std::abs(v.velocity.y() - cell.vy) <= s.speed_tolerance;
}

PushBound sweep_bound(const PushSweepSettings& s, const SweepCell& cell, const LoggedState& ls) {
  const PushState& state = ls.state;
  const RobotDescription& robot = s.base.robot;
  const WalkingControllerSettings& c = s.base.controller;
  const double mass = robot.mass * s.base.lipm.mass_scale;
  const Vec2 u = cell.direction();
  PushBound b = push_bound(c, robot, mass, state, u, cell.push_duration, s.bound_steps);
  const FreeTimingBound usable =
      free_timing_push_bound(c, robot, mass, state, u, cell.push_duration, s.bound_steps,
                             controller_step_timing(c, state.time_left));
  b.usable_impulse = usable.impulse;
  b.usable_time_left = usable.time_left;
  StepTimingLimits free;
  free.min_duration = s.bound_min_step_time_resolved();
  free.max_duration = s.bound_max_step_time_resolved();
  free.current_step_by_reach = true;
  // The free-timing bound of the support the measured contact allows: the largest over them.
  bool first = true;
  for (const PushState& st : ls.supports.empty() ? std::vector<PushState>{state} : ls.supports) {
    const FreeTimingBound fb =
        free_timing_push_bound(c, robot, mass, st, u, cell.push_duration, s.bound_steps, free);
    if (first || fb.impulse > b.free_impulse) {
      b.free_impulse = fb.impulse;
      b.free_time_left = fb.time_left;
      b.free_planned_stance = st.stance_left == state.stance_left;
    }
    first = false;
  }
  return b;
}

CellResult evaluate_cell(const PushSweepSettings& s, const SweepCell& cell, const RunFunction& run,
                         const std::atomic<bool>* stop) {
  const auto t0 = std::chrono::steady_clock::now();
  CellResult r;
  r.cell = cell;
  r.sim = s.sim.str();
  r.mode = sweep_mode(s);
  auto stopped = [&] { return stop && stop->load(); };
  const auto passes = [&](const RunLog& log) {
    return !log.fallen && walks_at_command(s, cell, log);
  };
  const RunLog baseline = run(cell_scenario(s, cell, 0.0));
  r.runs = 1;
  const LoggedState ls = state_at(baseline, cell.push_time, s.base.robot.omega());
  if (ls.ok) r.bound = sweep_bound(s, cell, ls);
  if (baseline.fallen) {
    r.status = CellStatus::kBaselineFell;
  } else if (!passes(baseline)) {
    r.status = CellStatus::kBaselineOffSpeed;
  } else {
    const auto survives = [&](double j) {
      if (stopped()) throw std::runtime_error("interrupted");
      ++r.runs;
      return passes(run(cell_scenario(s, cell, j)));
    };
    try {
      const BisectionResult b = bisect_threshold(survives, 0.0, s.max_impulse, s.tolerance);
      r.survived_impulse = b.survived;
      r.fell_impulse = b.fell;
      r.status = b.above_max ? CellStatus::kAboveMax : CellStatus::kOk;
    } catch (const std::runtime_error& e) {
      if (!stopped()) throw;
      r.runs = -1;
      return r;
    }
    if (!ls.ok) r.status = CellStatus::kNoSingleSupport;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto ratio_to = [&](double bound) {
    return ls.ok && bound > 0.0 ? r.survived_impulse / bound : nan;
  };
  r.ratio = ratio_to(r.bound.impulse);
  r.usable_ratio = ratio_to(r.bound.usable_impulse);
  r.free_ratio = ratio_to(r.bound.free_impulse);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<CellResult> run_sweep(const PushSweepSettings& settings, const RunFunction& run,
                                  const SweepCallbacks& cb) {
  const std::vector<SweepCell> grid = sweep_grid(settings);
  std::vector<SweepCell> pending;
  for (const SweepCell& c : grid)
    if (!cb.skip || !cb.skip(c)) pending.push_back(c);
  std::vector<CellResult> done;
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      if (failed.load() || (cb.stop && cb.stop->load())) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= pending.size()) return;
      try {
        CellResult r = evaluate_cell(settings, pending[i], run, cb.stop);
        if (r.runs < 0) return;  // interrupted
        std::lock_guard<std::mutex> lock(mutex);
        done.push_back(r);
        if (cb.on_cell) cb.on_cell(done.back());
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
    }
  };
  const int n = std::max(1, std::min<int>(settings.jobs, static_cast<int>(pending.size())));
  std::vector<std::thread> threads;
  for (int k = 0; k < n; ++k) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return done;
}

}  // namespace cpwalk
