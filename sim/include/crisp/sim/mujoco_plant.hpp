#pragma once
// MuJoCo 2.2 as the robot: the default backend of `crisp run`. Torques enter as joint
// forces; one write() advances the physics by one control period.
#include <memory>
#include <string>

#include "crisp/control/parameters.hpp"
#include "crisp/loop/backend.hpp"
#include "crisp/model/model.hpp"

namespace crisp::sim {

struct PlantOptions {
  double period = 0.001;            // control period (s); physics substeps inside
  int substeps = 1;                 // physics steps per period
  bool firmware_gravity_compensation = false;  // like Franka: the plant cancels gravity
  bool friction = true;             // sigmoid joint friction the controller may not know
  control::FrictionParameters true_friction;   // the plant's "true" friction (per joint)
  double payload_mass = 0.0;        // extra mass at the end effector (kg), unknown to the model
  Vector3d payload_com = Vector3d::Zero();      // in the end-effector frame
  double noise_q = 0.0;             // measurement noise std (rad)
  double noise_qd = 0.0;            // (rad/s)
  double noise_tau = 0.0;           // (Nm)
  std::string scene = "none";       // none | table | wall: contact geometry
  unsigned seed = 1;
  bool free_running = false;        // --fast: no real-time pacing
};

class MujocoPlant : public loop::Backend {
 public:
  MujocoPlant(const std::string& mjcf_path, const Model& model, const PlantOptions& options);
  ~MujocoPlant() override;

  std::string name() const override;
  int dof() const override;
  void start(const loop::BackendState& initial) override;
  loop::BackendStatus read(loop::BackendState& state) noexcept override;
  loop::BackendStatus write(const VectorX& tau) noexcept override;
  void stop() noexcept override;
  bool freeRunning() const override;

  // Outside the loop: put the arm at q (at rest), e.g. the home pose.
  void setConfiguration(const VectorX& q);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::sim
