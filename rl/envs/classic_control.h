// Gymnasium's classic-control environments, constant for constant and with
// the same Euler steps: CartPole-v1, MountainCar-v0, Pendulum-v1. The time
// limits of the registered versions (500, 200, 200 steps) come from
// TimeLimit, as in Gymnasium: make_cartpole() etc. give the wrapped ones.
// Observations are float64 (Gymnasium hands out float32 copies of its
// float64 state; Arbor keeps the state's precision).
#pragma once

#include <array>

#include "rl/env.h"

namespace arbor::rl {

class CartPole : public Env<Box, Discrete> {
 public:
  static constexpr double kGravity = 9.8, kMassCart = 1.0, kMassPole = 0.1;
  static constexpr double kTotalMass = kMassCart + kMassPole, kLength = 0.5;  // half the pole
  static constexpr double kPoleMassLength = kMassPole * kLength, kForce = 10.0, kTau = 0.02;
  static constexpr double kThetaLimit = 12 * 2 * 3.14159265358979323846 / 360, kXLimit = 2.4;

  // The pole and cart (Gymnasium's by default); federated clients each get
  // a slightly different one.
  struct Physics {
    double mass_cart = kMassCart;
    double mass_pole = kMassPole;
    double length = kLength;  // half the pole
  };
  CartPole();
  explicit CartPole(Physics physics);
  const Physics& physics() const { return physics_; }
  std::pair<std::vector<double>, Info> reset(
      std::optional<std::uint64_t> seed = std::nullopt) override;
  StepResult<std::vector<double>> step(const std::int64_t& action) override;
  const Box& observation_space() const override { return obs_; }
  const Discrete& action_space() const override { return act_; }

  // Sets (x, x_dot, theta, theta_dot) and starts an episode from it.
  void set_state(const std::array<double, 4>& s);
  const std::array<double, 4>& state() const { return s_; }
  void save(Checkpoint& c, const std::string& prefix) const override;
  void restore(const Checkpoint& c, const std::string& prefix) override;

 private:
  Box obs_;
  Discrete act_{2};
  Physics physics_;
  double total_mass_, pole_mass_length_;
  std::array<double, 4> s_{};
  Rng rng_{0};
  EpisodeGuard guard_;
};

class MountainCar : public Env<Box, Discrete> {
 public:
  static constexpr double kMinPosition = -1.2, kMaxPosition = 0.6, kMaxSpeed = 0.07;
  static constexpr double kGoalPosition = 0.5, kGoalVelocity = 0.0;
  static constexpr double kForce = 0.001, kGravity = 0.0025;

  MountainCar();
  std::pair<std::vector<double>, Info> reset(
      std::optional<std::uint64_t> seed = std::nullopt) override;
  StepResult<std::vector<double>> step(const std::int64_t& action) override;
  const Box& observation_space() const override { return obs_; }
  const Discrete& action_space() const override { return act_; }
  void set_state(double position, double velocity);

 private:
  Box obs_;
  Discrete act_{3};
  double position_ = 0, velocity_ = 0;
  Rng rng_{0};
  EpisodeGuard guard_;
};

// Observation (cos theta, sin theta, theta_dot); action the torque in
// [-2, 2] (a torque out of range is clipped, as Gymnasium does, not
// refused); reward -(theta^2 + 0.1 theta_dot^2 + 0.001 u^2) on the state
// before the step, theta normalised to [-pi, pi).
class Pendulum : public Env<Box, Box> {
 public:
  static constexpr double kMaxSpeed = 8, kMaxTorque = 2, kDt = 0.05, kG = 10.0, kM = 1, kL = 1;

  Pendulum();
  std::pair<std::vector<double>, Info> reset(
      std::optional<std::uint64_t> seed = std::nullopt) override;
  StepResult<std::vector<double>> step(const std::vector<double>& action) override;
  const Box& observation_space() const override { return obs_; }
  const Box& action_space() const override { return act_; }
  void set_state(double theta, double theta_dot);
  double theta() const { return theta_; }
  double theta_dot() const { return theta_dot_; }

 private:
  std::vector<double> observation() const;
  Box obs_, act_;
  double theta_ = 0, theta_dot_ = 0;
  Rng rng_{0};
  EpisodeGuard guard_;
};

inline TimeLimit<CartPole> make_cartpole(CartPole::Physics physics = {}) {
  return TimeLimit<CartPole>(CartPole(physics), 500);
}
inline TimeLimit<MountainCar> make_mountain_car() {
  return TimeLimit<MountainCar>(MountainCar(), 200);
}
inline TimeLimit<Pendulum> make_pendulum() { return TimeLimit<Pendulum>(Pendulum(), 200); }

}  // namespace arbor::rl
