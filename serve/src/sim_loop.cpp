#include "cpwalk/serve/sim_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace cpwalk::serve {

namespace {
using Clock = std::chrono::steady_clock;

std::chrono::nanoseconds wall_period(double period, double speed) {
  return std::chrono::nanoseconds(static_cast<long long>(1e9 * period / speed));
}
}  // namespace

SimLoop::SimLoop(LiveFactory factory, SaveFunction save)
    : factory_(std::move(factory)),
      save_(std::move(save)),
      sim_(factory_()),
      scene_(sim_->scene()) {
  inbox_.reserve(kInbox);
  draining_.reserve(kInbox);
  frame_.geom_poses.assign(7 * scene_.geoms.size(), 0.0);
  published_.geom_poses = frame_.geom_poses;
  const int stride = static_cast<int>(std::lround(2 * scene_.step_duration / scene_.period));
  com_history_.assign(static_cast<std::size_t>(std::max(stride, 1)) + 1, {0.0, Vec2::Zero()});
  status_.recording = static_cast<bool>(save_);
  sim_->frame(frame_);
  publish();
}

SimLoop::~SimLoop() { stop(); }

void SimLoop::start(bool paused, double speed) {
  status_.paused = paused;
  status_.speed = speed;
  thread_ = std::thread([this] { run(); });
}

void SimLoop::stop() {
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (saver_.joinable()) saver_.join();
}

bool SimLoop::submit(const ClientMessage& m) {
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    if (inbox_.size() >= kInbox) return false;
    inbox_.push_back(Op{m, cycles_.load(), Clock::now()});
  }
  if (m.type != MessageType::kCommand && m.type != MessageType::kPush &&
      m.type != MessageType::kPull)
    wake_.notify_all();  // pacing changes take effect at once, the rest at the next cycle
  return true;
}

void SimLoop::snapshot(LiveFrame& frame, LoopStatus& status, long& version) const {
  std::lock_guard<std::mutex> lock(frame_mutex_);
  frame = published_;
  status = published_status_;
  version = version_;
}

std::vector<std::string> SimLoop::take_events() {
  std::lock_guard<std::mutex> lock(frame_mutex_);
  std::vector<std::string> e;
  e.swap(events_);
  return e;
}

void SimLoop::post_event(std::string json) {
  std::lock_guard<std::mutex> lock(frame_mutex_);
  if (events_.size() < 16) events_.push_back(std::move(json));
}

// The loop: cycle k starts at start + k·T/speed; a cycle that starts more than a period late
// resets the schedule (no burst of catch-up cycles after a pause or a slow cycle).
void SimLoop::run() {
  auto next = Clock::now();
  while (!stop_) {
    drain();
    if (stop_) break;
    const auto now = Clock::now();
    const auto period = wall_period(scene_.period, status_.speed);
    std::unique_lock<std::mutex> lock(inbox_mutex_);
    if (status_.paused && !single_step_) {
      wake_.wait_for(lock, std::chrono::milliseconds(50));
      next = Clock::now();
      continue;
    }
    if (!single_step_ && now < next) {
      wake_.wait_until(lock, next);
      continue;
    }
    lock.unlock();
    if (now - next > period) {
      ++status_.late_cycles;
      next = now;
    }
    single_step_ = false;
    one_cycle();
    next += period;
  }
}

void SimLoop::drain() {
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    draining_.swap(inbox_);  // both reserved: no allocation
  }
  for (const Op& op : draining_) apply(op);
  draining_.clear();
}

void SimLoop::apply(const Op& op) {
  const ClientMessage& m = op.msg;
  switch (m.type) {
    case MessageType::kCommand:
      sim_->set_command(m.command);
      pending_command_ = op;  // reported once the cycle that uses it has run (one_cycle)
      have_pending_command_ = true;
      break;
    case MessageType::kPush:
      sim_->push(m.impulse, m.duration);
      ++status_.pushes;
      status_.last_push = m.impulse;
      status_.last_push_time = frame_.time;
      break;
    case MessageType::kPull:
      sim_->pull_hands(m.force, m.duration);
      break;
    case MessageType::kSpeed:
      status_.speed = m.factor;
      break;
    case MessageType::kPause:
      status_.paused = m.paused;
      break;
    case MessageType::kStep:
      single_step_ = status_.paused;
      break;
    case MessageType::kReset:
      reset(false);
      break;
    case MessageType::kSave:
      reset(true);
      break;
  }
  publish();
}

void SimLoop::reset(bool save) {
  if (save && !save_) {
    post_event(error_json("save: the server was started without an output directory"));
    return;
  }
  std::unique_ptr<LiveSimulation> fresh;
  try {
    fresh = factory_();
  } catch (const std::exception& e) {
    post_event(error_json(std::string("reset failed: ") + e.what()));
    return;
  }
  std::swap(sim_, fresh);
  if (save) {
    if (saver_.joinable()) saver_.join();
    const int index = ++save_index_;
    saver_ = std::thread([this, old = std::move(fresh), index]() mutable {
      try {
        post_event(saved_json(save_(old->finish(), index), ""));
      } catch (const std::exception& e) {
        post_event(saved_json("", std::string("save failed: ") + e.what()));
      }
    });
  }
  status_.pushes = 0;
  status_.last_push_time = -1.0;
  status_.cmd_seq = -1;
  have_pending_command_ = false;
  history_count_ = 0;
  timing_count_ = 0;
  sim_->frame(frame_);
}

void SimLoop::one_cycle() {
  const auto t0 = Clock::now();
  const bool stepped = sim_->step();
  const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  if (!stepped) return;         // fallen or over: the last frame stays published
  if (have_pending_command_) {  // the command this cycle used: arrival -> this cycle's start
    status_.cmd_seq = pending_command_.msg.seq;
    status_.cmd_latency_cycles = cycles_.load() - pending_command_.arrival;
    status_.cmd_latency_ms =
        std::chrono::duration<double, std::milli>(t0 - pending_command_.arrived).count();
    have_pending_command_ = false;
  }
  ++cycles_;
  sim_->frame(frame_);
  update_timing(us);
  update_velocity();
  publish();
}

void SimLoop::update_timing(double us) {
  step_us_[timing_count_++ % kTimingWindow] = us;
  const std::size_t n = std::min(timing_count_, kTimingWindow);
  std::array<double, kTimingWindow> v = step_us_;
  std::sort(v.begin(), v.begin() + static_cast<long>(n));
  status_.step_us_median = v[n / 2];
  status_.step_us_p99 = v[std::min(n - 1, static_cast<std::size_t>(0.99 * (n - 1) + 0.5))];
}

// The CoM's mean velocity over the last stride (two steps), in the robot frame: what a stride
// of walking actually moved, as the logs' stride-averaged velocity.
void SimLoop::update_velocity() {
  const std::size_t cap = com_history_.size();
  const Vec2 c(frame_.com.x(), frame_.com.y());
  com_history_[history_head_] = {frame_.time, c};
  history_head_ = (history_head_ + 1) % cap;
  history_count_ = std::min(history_count_ + 1, cap);
  if (history_count_ < 2) return;
  const auto& oldest = com_history_[(history_head_ + cap - history_count_) % cap];
  const double dt = frame_.time - oldest.first;
  if (dt <= 0) return;
  status_.velocity = rotation2(frame_.yaw).transpose() * (c - oldest.second) / dt;
}

void SimLoop::publish() {
  std::lock_guard<std::mutex> lock(frame_mutex_);
  published_ = frame_;  // the geom vectors have the same size: no allocation
  published_status_ = status_;
  published_status_.clients = clients_;
  published_status_.driver = driver_;
  ++version_;
}

}  // namespace cpwalk::serve
