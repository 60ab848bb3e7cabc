#include <sim/ptu_model.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sim {

PtuModel::PtuModel(const PtuParams& p, double pan, double tilt) : params_(p) {
  if (!(p.pan_max > p.pan_min) || !(p.tilt_max > p.tilt_min))
    throw std::invalid_argument("PTU parameters: empty pan or tilt range");
  if (!(p.max_rate > 0) || !(p.max_accel > 0) || !(p.resolution > 0) || !(p.substep > 0) ||
      p.latency < 0)
    throw std::invalid_argument(
        "PTU parameters: rate, acceleration, resolution and substep must be positive");
  if (p.resolution > std::min(p.pan_max - p.pan_min, p.tilt_max - p.tilt_min))
    throw std::invalid_argument("PTU parameters: resolution larger than the range");
  pan_.position = pan_.target = to_step(pan, p.pan_min, p.pan_max);
  tilt_.position = tilt_.target = to_step(tilt, p.tilt_min, p.tilt_max);
}

double PtuModel::quantise(double a) const {
  return params_.resolution * std::nearbyint(a / params_.resolution);
}

double PtuModel::to_step(double angle, double lo, double hi) const {
  const double r = params_.resolution;
  const double first = std::ceil(lo / r - 1e-9), last = std::floor(hi / r + 1e-9);
  return r * std::clamp(std::nearbyint(angle / r), first, last);
}

void PtuModel::command(double t, double pan, double tilt) {
  if (count_ == kQueue) {  // drop the oldest pending
    head_ = (head_ + 1) % kQueue;
    --count_;
    ++dropped_;
  }
  queue_[(head_ + count_) % kQueue] = Pending{t + params_.latency, pan, tilt};
  ++count_;
}

void PtuModel::move(PtuAxis& x, double h, double lo, double hi) const {
  const double a = params_.max_accel, v_max = params_.max_rate;
  const double error = x.target - x.position;
  // The fastest speed from which the axis still stops on the target, braking by
  // a·h a substep: n·a·h travels a·h²·n(n+1)/2, so n = √(1/4 + 2|e|/(a h²)) − 1/2
  // (→ √(2a|e|) for h → 0); and no faster than reaches the target in this substep.
  const double n = std::sqrt(0.25 + 2 * std::abs(error) / (a * h * h)) - 0.5;
  const double reach = std::min({v_max, n * a * h, std::abs(error) / h});
  const double v_wanted = std::copysign(reach, error);
  x.velocity += std::clamp(v_wanted - x.velocity, -a * h, a * h);
  x.position += x.velocity * h;
  if (std::abs(x.target - x.position) <= 1e-9) {
    // Arrived (the last substep is slower than 2·a·h): the motor holds the step.
    x.position = x.target;
    x.velocity = 0;
  }
  if (x.position <= lo || x.position >= hi) {  // mechanical stop
    x.position = std::clamp(x.position, lo, hi);
    x.velocity = 0;
  }
}

void PtuModel::advance(double t) {
  while (t_ < t) {
    while (count_ > 0 && queue_[head_].at <= t_) {
      const Pending& c = queue_[head_];
      pan_.target = to_step(c.pan, params_.pan_min, params_.pan_max);
      tilt_.target = to_step(c.tilt, params_.tilt_min, params_.tilt_max);
      head_ = (head_ + 1) % kQueue;
      --count_;
    }
    // Step to the next of: a substep, the end, the next command's effect.
    double next = std::min(t, t_ + params_.substep);
    if (count_ > 0 && queue_[head_].at > t_) next = std::min(next, queue_[head_].at);
    const double h = next - t_;
    move(pan_, h, params_.pan_min, params_.pan_max);
    move(tilt_, h, params_.tilt_min, params_.tilt_max);
    t_ = next;
  }
}

}  // namespace sim
