#include "smbc/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smbc::sim {

bool SimResult::all_reached() const {
  return std::all_of(robots.begin(), robots.end(), [](const RobotResult& r) { return r.reached; });
}
bool SimResult::any_collision() const {
  return std::any_of(robots.begin(), robots.end(), [](const RobotResult& r) { return r.collided; });
}

Simulation::Simulation(const Scenario& scenario) : scenario_(scenario) {
  std::seed_seq seq{scenario.seed};
  std::vector<std::uint64_t> seeds(scenario.robots.size());
  seq.generate(seeds.begin(), seeds.end());
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const RobotSpec& r = scenario.robots[i];
    plants_.emplace_back(r.config, r.start, r.noise);
    controllers_.emplace_back(scenario.controller, r.config);
    rngs_.emplace_back(seeds[i]);
  }
  for (const MovingObstacle& m : scenario.world.moving) {
    // The shape is defined around the origin: its farthest bounding-box corner bounds its reach.
    const Aabb box = bounds(m.shape);
    mover_reach_.push_back(std::hypot(std::max(-box.min.x(), box.max.x()), std::max(-box.min.y(), box.max.y())));
  }
  done_.assign(plants_.size(), false);
  result_.robots.resize(plants_.size());
  for (auto& r : result_.robots) r.min_clearance_m = std::numeric_limits<double>::infinity();
}

std::vector<Circle> Simulation::others(std::size_t self) const {
  std::vector<Circle> out;
  for (std::size_t j = 0; j < plants_.size(); ++j)
    if (j != self) out.push_back({plants_[j].pose().position(), scenario_.robots[j].config.body_radius});
  return out;
}

void Simulation::fill_movers(std::size_t self) {
  movers_.clear();
  for (std::size_t k = 0; k < scenario_.world.moving.size(); ++k) {
    const MovingObstacle& m = scenario_.world.moving[k];
    movers_.push_back({position_at(m, t_), velocity_at(m, t_), mover_reach_[k]});
  }
  for (std::size_t j = 0; j < plants_.size(); ++j) {
    if (j == self) continue;
    const control::Pose2 p = plants_[j].pose();
    movers_.push_back({p.position(), plants_[j].velocity().v * control::Vec2(std::cos(p.yaw), std::sin(p.yaw)),
                       scenario_.robots[j].config.body_radius});
  }
}

bool Simulation::step(const std::function<void(const TickRecord&)>& on_tick) {
  const std::size_t n = plants_.size();
  const double dt = scenario_.dt;
  // Only whole ticks, so that the run never ends after its duration.
  if (std::all_of(done_.begin(), done_.end(), [](bool d) { return d; }) || t_ + dt > scenario_.duration + 1e-9)
    return false;
  std::vector<control::WheelSpeeds> commands(n);
  if (source_) {
    sourced_.assign(n, {});
    source_(*this, sourced_);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<Circle> other = others(i);
    const WorldSnapshot world(scenario_.world, t_, other);
    const control::Pose2 truth = plants_[i].pose();
    TickRecord rec;
    rec.t = t_;
    rec.robot = i;
    rec.pose = truth;
    rec.velocity = plants_[i].velocity();
    rec.clearance = world.clearance(truth.position()) - scenario_.robots[i].config.body_radius;
    RobotResult& res = result_.robots[i];
    res.min_clearance_m = std::min(res.min_clearance_m, rec.clearance);
    // Also a robot that has arrived: parked at its goal and then hit, it has collided.
    if (!res.collided && rec.clearance < 0.0) {
      res.collided = true;
      if (!done_[i]) res.time_s = t_;
      done_[i] = true;
    }
    if (!done_[i]) {
      if (source_) {
        rec.command = sourced_[i].wheels;
        rec.trace = sourced_[i].trace;
      } else {
        ranges_ = sense(world, truth, scenario_.sensor, rngs_[i]);
        fill_movers(i);
        const control::ControlOutput out = controllers_[i].step(
            {t_, dt, plants_[i].measured_pose(rngs_[i]), true, scenario_.robots[i].goal, ranges_, std::nullopt, movers_});
        rec.command = out.wheels;
        rec.trace = out.trace;
      }
      if (rec.trace.goal_reached) {
        res.reached = true;
        done_[i] = true;
        res.time_s = t_;
      }
    }
    commands[i] = rec.command;
    if (on_tick) on_tick(rec);
  }
  for (std::size_t i = 0; i < n; ++i) {
    // A collided body stops dead: it does not brake into the obstacle at its wheels' limits.
    if (result_.robots[i].collided) {
      plants_[i].stop();
      continue;
    }
    const control::Vec2 before = plants_[i].pose().position();
    plants_[i].step(commands[i], dt, rngs_[i]);
    result_.robots[i].path_length_m += (plants_[i].pose().position() - before).norm();
  }
  ++tick_;
  t_ = tick_ * dt;
  result_.end_time = t_;
  for (std::size_t i = 0; i < n; ++i)
    if (!done_[i]) result_.robots[i].time_s = t_;
  return true;
}

SimResult Simulation::run(const std::function<void(const TickRecord&)>& on_tick) {
  while (step(on_tick)) {
  }
  return result_;
}

}  // namespace smbc::sim
