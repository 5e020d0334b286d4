#include "rl/envs/classic_control.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rl/random.h"

namespace arbor::rl {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

CartPole::CartPole() : CartPole(Physics{}) {}

CartPole::CartPole(Physics physics)
    : obs_({4}, {-2 * kXLimit, -kInf, -2 * kThetaLimit, -kInf},
           {2 * kXLimit, kInf, 2 * kThetaLimit, kInf}, DType::kFloat64),
      physics_(physics),
      total_mass_(physics.mass_cart + physics.mass_pole),
      pole_mass_length_(physics.mass_pole * physics.length) {
  if (!(physics.mass_cart > 0 && physics.mass_pole > 0 && physics.length > 0))
    throw std::invalid_argument("CartPole: masses and length must be positive");
}

std::pair<std::vector<double>, Info> CartPole::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.reseed(*seed);
  for (double& v : s_) v = uniform(rng_, -0.05, 0.05);
  guard_.started();
  return {{s_.begin(), s_.end()}, {}};
}

void CartPole::set_state(const std::array<double, 4>& s) {
  s_ = s;
  guard_.started();
}

void CartPole::save(Checkpoint& c, const std::string& prefix) const {
  c.put(prefix + "cartpole.state", std::span<const double>(s_));
  c.put(prefix + "cartpole.live", std::uint64_t{guard_.live()});
  rl::save(c, prefix + "cartpole.rng", rng_);
}

void CartPole::restore(const Checkpoint& c, const std::string& prefix) {
  const std::vector<double> s = c.doubles(prefix + "cartpole.state", 4);
  std::copy(s.begin(), s.end(), s_.begin());
  guard_.set_live(c.word(prefix + "cartpole.live") != 0);
  rl::restore(c, prefix + "cartpole.rng", rng_);
}

StepResult<std::vector<double>> CartPole::step(const std::int64_t& action) {
  check_action(act_, action);
  guard_.check();
  auto& [x, x_dot, theta, theta_dot] = s_;
  const double force = action == 1 ? kForce : -kForce;
  const double c = std::cos(theta), s = std::sin(theta);
  // Grouped as Gymnasium writes it (x**2 is one rounding), so every step
  // rounds the same way.
  const double temp = (force + pole_mass_length_ * (theta_dot * theta_dot) * s) / total_mass_;
  const double theta_acc =
      (kGravity * s - c * temp) /
      (physics_.length * (4.0 / 3.0 - physics_.mass_pole * (c * c) / total_mass_));
  const double x_acc = temp - pole_mass_length_ * theta_acc * c / total_mass_;
  x = x + kTau * x_dot;
  x_dot = x_dot + kTau * x_acc;
  theta = theta + kTau * theta_dot;
  theta_dot = theta_dot + kTau * theta_acc;
  const bool terminated =
      x < -kXLimit || x > kXLimit || theta < -kThetaLimit || theta > kThetaLimit;
  guard_.ended(terminated);
  return {{s_.begin(), s_.end()}, 1.0, terminated, false, {}};
}

MountainCar::MountainCar()
    : obs_({2}, {kMinPosition, -kMaxSpeed}, {kMaxPosition, kMaxSpeed}, DType::kFloat64) {}

std::pair<std::vector<double>, Info> MountainCar::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.reseed(*seed);
  position_ = uniform(rng_, -0.6, -0.4);
  velocity_ = 0;
  guard_.started();
  return {{position_, velocity_}, {}};
}

void MountainCar::set_state(double position, double velocity) {
  position_ = position;
  velocity_ = velocity;
  guard_.started();
}

StepResult<std::vector<double>> MountainCar::step(const std::int64_t& action) {
  check_action(act_, action);
  guard_.check();
  velocity_ += static_cast<double>(action - 1) * kForce + std::cos(3 * position_) * (-kGravity);
  velocity_ = std::clamp(velocity_, -kMaxSpeed, kMaxSpeed);
  position_ += velocity_;
  position_ = std::clamp(position_, kMinPosition, kMaxPosition);
  if (position_ == kMinPosition && velocity_ < 0) velocity_ = 0;
  const bool terminated = position_ >= kGoalPosition && velocity_ >= kGoalVelocity;
  guard_.ended(terminated);
  return {{position_, velocity_}, -1.0, terminated, false, {}};
}

Pendulum::Pendulum()
    : obs_({3}, {-1.0, -1.0, -kMaxSpeed}, {1.0, 1.0, kMaxSpeed}, DType::kFloat64),
      act_({1}, -kMaxTorque, kMaxTorque, DType::kFloat32) {}

std::pair<std::vector<double>, Info> Pendulum::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.reseed(*seed);
  theta_ = uniform(rng_, -kPi, kPi);
  theta_dot_ = uniform(rng_, -1.0, 1.0);
  guard_.started();
  return {observation(), {}};
}

void Pendulum::set_state(double theta, double theta_dot) {
  theta_ = theta;
  theta_dot_ = theta_dot;
  guard_.started();
}

std::vector<double> Pendulum::observation() const {
  return {std::cos(theta_), std::sin(theta_), theta_dot_};
}

StepResult<std::vector<double>> Pendulum::step(const std::vector<double>& action) {
  if (action.size() != 1 || !std::isfinite(action[0]))
    throw SpaceError("Pendulum: the action is one finite torque, in " + act_.describe());
  guard_.check();
  const double u = std::clamp(action[0], -kMaxTorque, kMaxTorque);
  // Python's modulo: the result takes the divisor's sign.
  const double angle = std::fmod(std::fmod(theta_ + kPi, 2 * kPi) + 2 * kPi, 2 * kPi) - kPi;
  const double cost = angle * angle + 0.1 * (theta_dot_ * theta_dot_) + 0.001 * (u * u);
  double thdot =
      theta_dot_ + (3 * kG / (2 * kL) * std::sin(theta_) + 3.0 / (kM * kL * kL) * u) * kDt;
  thdot = std::clamp(thdot, -kMaxSpeed, kMaxSpeed);
  theta_ = theta_ + thdot * kDt;
  theta_dot_ = thdot;
  return {observation(), -cost, false, false, {}};
}

}  // namespace arbor::rl
