#pragma once
/// @file
/// @brief Push-recovery sweep (issue 6 §1, docs/sweep.md): a grid of push directions × push
/// times, the largest survived impulse per cell and its capturability bound.
//
// Push-recovery sweep (issue 6 §1, docs/sweep.md): a grid of push directions × push times within
// one single-support step, while stepping in place or walking; for each cell the largest
// survived impulse found by bisection and the LIPM N-step capturability bound of the state at
// the push time (analysis/capturability.hpp).
//
// The sweep knows nothing about simulators: it takes a run function (scenario → RunLog), so the
// same grid runs on the ideal robot (run_scenario) or the full robot (mujoco::run_scenario_mujoco,
// supplied by the caller), and the core library does not depend on MuJoCo.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cpwalk/analysis/capturability.hpp"
#include "cpwalk/settings/scenario.hpp"
#include "cpwalk/settings/sweep_settings.hpp"
#include "cpwalk/sim/scenario_runner.hpp"

namespace cpwalk {

/// One cell of the grid: a push direction and a push time, with the run it is measured in.
struct SweepCell {
  /**@{*/
  /// @brief Indices of the cell in the grid (direction, push time).
  int direction_index = 0, phase_index = 0;
  /**@}*/
  double direction_deg = 0.0;  ///< deg, world frame, CCW from +x
  double phase = 0.0;          ///< elapsed fraction of the pushed step at the push start
  /**@{*/
  /// @brief Constant command from t = 0 (robot frame; m/s, m/s, rad/s).
  double vx = 0.0, vy = 0.0, wz = 0.0;
  /**@}*/
  double duration_s = 0.0;     ///< s, length of every run of the cell
  double push_time = 0.0;      ///< s, start of the push
  double push_duration = 0.0;  ///< s
  Vec2 direction() const;      ///< unit vector of direction_deg
};

/// @brief How a cell's bisection ended.
enum class CellStatus : int {
  kOk = 0,               ///< bracket found: survived_impulse survives, fell_impulse falls
  kBaselineFell = 1,     ///< the robot falls without a push: survived 0
  kAboveMax = 2,         ///< even max_impulse is survived: survived = max_impulse
  kNoSingleSupport = 3,  ///< the robot is not in single support at the push time (no bound)
  kBaselineOffSpeed = 4  ///< campaign: without a push the robot is not at the command's speed
};
/// @brief Every status, for parsing.
inline constexpr CellStatus kCellStatuses[] = {CellStatus::kOk, CellStatus::kBaselineFell,
                                               CellStatus::kAboveMax, CellStatus::kNoSingleSupport,
                                               CellStatus::kBaselineOffSpeed};
/// @brief The status' name as written in cells.csv.
std::string_view to_string(CellStatus s);

/// The result of one cell.
struct CellResult {
  SweepCell cell;  ///< the cell
  /**@{*/
  /// @brief Simulator name; "stepping" or "walking".
  std::string sim, mode;
  /**@}*/
  CellStatus status = CellStatus::kOk;  ///< how the bisection ended
  double survived_impulse = 0.0;        ///< N·s, largest impulse survived
  double fell_impulse = 0.0;  ///< N·s, smallest impulse found to fall (survived + ≤ tolerance)
  PushBound bound;            ///< the capturability bound and its parts
  double ratio = 0.0;         ///< survived / bound.impulse, fixed timing (NaN when it is ≤ 0)
  double usable_ratio = 0.0;  ///< survived / bound.usable_impulse (NaN when that is ≤ 0)
  double free_ratio = 0.0;    ///< survived / bound.free_impulse, the headline (NaN when ≤ 0)
  int runs = 0;               ///< simulations run for the cell
  double wall_s = 0.0;        ///< s of wall time for the cell
};

/// The cells of the grid, direction-major.
std::vector<SweepCell> sweep_grid(const PushSweepSettings& s);

/// The mode written in cells.csv: "walking" or "stepping".
std::string sweep_mode(const PushSweepSettings& s);

/// The scenario of one run of `cell`: the base scenario, the cell's constant command from t = 0,
/// its duration and one push of `impulse` N·s along the cell's direction (none when 0).
Scenario cell_scenario(const PushSweepSettings& s, const SweepCell& cell, double impulse);

/// The state at time `t` read from a run's log (docs/sweep.md, "The state and the support at the
/// push"): the capture point, the controller's stance foot, the swing foot and the time left in
/// the step (from the `planned_support` column when the log has one, else `support`). The ideal
/// robot's rows hold the state at the cycle's start: ξ advanced from it under the cycle's applied
/// ZMP (exact on the LIPM). The full robot's (`true_cp_*`, `lsole_*`, `rsole_*`, the soles'
/// forces) hold the true state at the cycle's end: ξ between the two cycle ends around t along
/// the LIPM's exponential that joins them, the true swing sole, and `supports`: the stance feet
/// the measured contact allows at t (a sole loaded at either end), each with the other foot as
/// the current step's swing foot. `ok` is false when the plan is not single support at `t`.
struct LoggedState {
  PushState state;  ///< the state at t with the planned stance foot
  /// the supports the free-timing bound takes the largest over (empty: `state` only)
  std::vector<PushState> supports;
  bool ok = false;  ///< single support at t
};
/// @brief The state at time `t` of a run (see LoggedState); `omega` of the simulated robot (1/s).
LoggedState state_at(const RunLog& log, double t, double omega);

/// The bounds of a cell from the unpushed run's state at the push time (docs/sweep.md): fixed
/// timing and the timing the controller can use with the planned stance foot, free timing in
/// [T_min, T_max] the largest over `ls.supports`.
PushBound sweep_bound(const PushSweepSettings& s, const SweepCell& cell, const LoggedState& ls);

/// The CoM velocity averaged over a window of a run, in the robot's frame (the yaw halfway
/// between the window's ends): the CoM displacement between the last log rows at or before
/// t_end and t_end − window, over their time difference (a log row is the start of a whole
/// control cycle, so the window ends up to two cycles before t_end). `ok` is false when the log
/// ends more than two cycles before t_end (a fall) or starts after t_end − window.
struct WindowVelocity {
  Vec2 velocity = Vec2::Zero();  ///< m/s, robot frame (x forward, y left)
  bool ok = false;               ///< the log covers the window
};
/// @brief See WindowVelocity.
WindowVelocity window_velocity(const RunLog& log, double t_end, double window);

/// The walking campaign's criterion (settings.recovery_time > 0): the velocity over the stride
/// (2 step_duration) ending recovery_time after the end of the cell's push is within
/// speed_tolerance of the cell's command in vx and vy. True when recovery_time is 0.
bool walks_at_command(const PushSweepSettings& s, const SweepCell& cell, const RunLog& log);

/// Outcome of a bisection on a monotone predicate survives(J).
struct BisectionResult {
  double survived = 0.0;   ///< largest J known to survive
  double fell = 0.0;       ///< smallest J known to fall (≥ survived)
  int evaluations = 0;     ///< calls of the predicate
  bool above_max = false;  ///< survives(hi) held: survived = fell = hi
};
/// Bisects [lo, hi] (survives(lo) is assumed) until fell − survived ≤ tolerance.
/// Throws ConfigError for a non-positive tolerance or hi < lo.
BisectionResult bisect_threshold(const std::function<bool(double)>& survives, double lo, double hi,
                                 double tolerance);

/// Runs a scenario on some simulator and returns its log (must be callable from several threads).
using RunFunction = std::function<RunLog(const Scenario&)>;

/// Measures one cell: the unpushed run (state and bound at the push time), then the bisection of
/// the largest impulse whose run passes: does not fall and, with recovery_time > 0, walks at
/// the command again (walks_at_command).
/// Returns early (with runs = −1) when `stop` becomes true.
CellResult evaluate_cell(const PushSweepSettings& s, const SweepCell& cell, const RunFunction& run,
                         const std::atomic<bool>* stop = nullptr);

/// Hooks of a sweep (each may be empty).
struct SweepCallbacks {
  std::function<bool(const SweepCell&)> skip;      ///< true: the cell is done already (resume)
  std::function<void(const CellResult&)> on_cell;  ///< each finished cell, called serialised
  const std::atomic<bool>* stop = nullptr;         ///< set (e.g. by SIGINT): finish no further cell
};

/// Runs every cell of the grid not skipped on `settings.jobs` threads; returns the finished cells
/// in completion order (interrupted cells are dropped). Rethrows the first error of a worker.
std::vector<CellResult> run_sweep(const PushSweepSettings& settings, const RunFunction& run,
                                  const SweepCallbacks& callbacks = {});

// ---- files (docs/sweep.md) ----

// Sweep settings files are read by io/yaml_io.hpp (load_sweep_settings_file) like every other
// settings file.

/// The columns of cells.csv, in order.
const std::vector<std::string>& sweep_csv_columns();
/// The header line of cells.csv (the columns joined by commas, no newline).
std::string sweep_csv_header();
/// One line of cells.csv (no newline), numbers with `digits` significant digits: 9 in cells.csv,
/// 17 to send a result between processes (parse_sweep_csv_row then restores every double).
std::string sweep_csv_row(const CellResult& r, int digits = 9);
/// A line of cells.csv back into a CellResult; nullopt for a torn line (wrong field count).
std::optional<CellResult> parse_sweep_csv_row(const std::string& line);
/// Rows of an existing cells.csv (missing file: none); for resuming and the summary. Throws
/// std::runtime_error when its header differs from sweep_csv_columns().
std::vector<CellResult> read_sweep_csv(const std::string& path);
/// summary.json: per simulator and per simulator/mode, cells, mean_ratio, min_ratio and more.
std::string sweep_summary_json(const std::vector<CellResult>& cells);

/// Identifies a cell across runs of a sweep (resume): simulator, mode, direction, phase, push
/// time and vx.
std::string sweep_cell_key(const std::string& sim, const std::string& mode, const SweepCell& c);
/// The file name of a cell's replay scenario: `<sim>_<mode>_d<deg>_p<phase index>.yaml`.
std::string sweep_replay_name(const CellResult& r);

}  // namespace cpwalk
