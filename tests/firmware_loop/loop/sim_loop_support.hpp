#pragma once
// The loop closed on the MuJoCo plant with the CRISP controller and a shipped FR3 preset,
// as `crisp run --robot fr3 --fast` does, for end-to-end tests. The plant carries the
// robot's friction (the preset's values: the controller's model is exact) and Franka's
// firmware gravity compensation.
#include <functional>
#include <memory>
#include <string>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/control/controller.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/presets/presets.hpp"
#include "crisp/sim/mujoco_plant.hpp"
#include "loop_test_support.hpp"

namespace crisp::test {

// Forwards to a backend, calling on_read on the loop thread each tick (to script events).
class ScriptedBackend : public loop::Backend {
 public:
  explicit ScriptedBackend(loop::Backend& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  int dof() const override { return inner_.dof(); }
  void configure(const loop::BackendState& initial) override { inner_.configure(initial); }
  loop::BackendStatus read(loop::BackendState& state) noexcept override {
    const loop::BackendStatus status = inner_.read(state);
    if (tick_ >= 0 && on_read) on_read(tick_, state);
    ++tick_;
    return status;
  }
  loop::BackendStatus write(const VectorX& tau) noexcept override { return inner_.write(tau); }
  void stop() noexcept override { inner_.stop(); }
  bool freeRunning() const override { return inner_.freeRunning(); }

  std::function<void(long tick, loop::BackendState& state)> on_read;

 private:
  loop::Backend& inner_;
  long tick_ = -1;  // -1: the loop's initial read in start()
};

struct SimLoop {
  Model model = loadFr3();
  presets::LoadedPreset preset;
  control::Controller controller;
  std::unique_ptr<sim::MujocoPlant> plant;
  std::unique_ptr<ScriptedBackend> backend;
  std::unique_ptr<loop::ControllerLaw> law;
  loop::LoopConfig config;

  VectorX home = fr3Home();

  // The arm starts at rest at `start` (the plant's home; default: the FR3's). real_time: paced
  // at 1 kHz (for a client across DDS) instead of as fast as possible.
  explicit SimLoop(const std::string& preset_name, const VectorX& start = fr3Home(),
                   bool real_time = false)
      : home(start) {
    preset =
        presets::loadRobotPreset(std::string(CRISP_DATA_DIR) + "/robots/fr3", preset_name, model);
    controller.configure(model, preset.parameters);
    sim::PlantOptions options;
    options.firmware_gravity_compensation = true;
    options.friction = true;
    options.true_friction = preset.parameters.friction;
    options.home = home;
    options.free_running = !real_time;
    plant = std::make_unique<sim::MujocoPlant>(robotFile("fr3", ".xml"), model, options);
    loop::BackendState initial;
    initial.q = home;
    initial.qd = VectorX::Zero(7);
    plant->configure(initial);
    backend = std::make_unique<ScriptedBackend>(*plant);
    law = std::make_unique<loop::ControllerLaw>(controller);
    config.safety.safe_damping = (VectorX(7) << 10, 10, 10, 10, 1, 1, 0.5).finished();
    config.log_capacity = 1 << 14;
    config.wait_for_log_space = !real_time;  // free-running: every record kept
  }

  Transform homePose() const {
    Data data(model);
    return framePose(model, data, home, model.end_effector);
  }

  // Runs to the end and drains the ring as it goes; the records, one per tick.
  std::vector<loop::TickRecord> run(loop::ControlLoop& loop) {
    std::vector<loop::TickRecord> records;
    loop.start();
    loop::TickRecord r;
    while (loop.running()) {
      while (loop.logRing()->pop(r)) records.push_back(r);
    }
    loop.join();
    while (loop.logRing()->pop(r)) records.push_back(r);
    return records;
  }
};

}  // namespace crisp::test
