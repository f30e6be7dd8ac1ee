// The plant's read() and write() run inside the 1 kHz tick: no heap, with every plant
// option on and contacts active. Every malloc and operator new in this binary is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/model/data.hpp"
#include "crisp/sim/mujoco_plant.hpp"
#include "plant_test_support.hpp"

// Eigen allocates with malloc, the standard library with operator new: count both.
// glibc lets a program replace malloc and forward to its __libc_ entry points.
namespace {
std::atomic<long> g_allocations{0};
}

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  ++g_allocations;
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t size) {
  if (void* p = malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { free(p); }
void operator delete[](void* p) noexcept { free(p); }
void operator delete(void* p, std::size_t) noexcept { free(p); }
void operator delete[](void* p, std::size_t) noexcept { free(p); }

namespace crisp {
namespace {

TEST(PlantNoAllocation, TenThousandTicksWithEveryOptionAndContact) {
  const test::PlantRobot robot = test::loadPlantRobot(test::robotFrames("fr3"));
  sim::PlantOptions options;
  options.home = robot.home;
  options.firmware_gravity_compensation = true;
  options.friction = true;
  options.true_friction = robot.friction;
  options.payload_mass = 0.5;
  options.payload_com = Vector3d(0.0, 0.0, 0.05);
  options.noise_q = 1e-5;
  options.noise_qd = 1e-3;
  options.noise_tau = 0.01;
  options.substeps = 2;
  options.scene = "table";
  sim::MujocoPlant plant(robot.mjcf, robot.model, options);
  Data data(robot.model);
  loop::BackendState state;
  plant.read(state);  // sizes the state's fixed-capacity vectors (no heap either way)
  Vector6 push = Vector6::Zero();
  push[2] = -15.0;
  Vector6 hand = Vector6::Zero();
  hand[1] = 1.0;
  VectorX tau(robot.model.dof());
  int contact_ticks = 0;
  int errors = 0;

  const long before = g_allocations.load();
  for (int k = 0; k < 10000; ++k) {
    if (plant.read(state) != loop::BackendStatus::kOk) ++errors;
    const Matrix6X& jacobian = frameJacobian(robot.model, data, state.q, robot.model.end_effector,
                                             ReferenceFrame::kLocalWorldAligned);
    tau = jacobian.transpose() * push - 3.0 * state.qd;
    if (k == 5000) plant.setExternalWrench(hand);
    if (plant.write(tau) != loop::BackendStatus::kOk) ++errors;
    if (state.wrench[2] > 1.0) ++contact_ticks;
  }
  const long allocations = g_allocations.load() - before;

  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(errors, 0);
  EXPECT_GT(contact_ticks, 1000);  // the contact path ran
}

TEST(PlantNoAllocation, TheCounterSeesEigenAndMujocoAllocations) {
  long before = g_allocations.load();
  Eigen::VectorXd heap_vector(1000);
  heap_vector.setZero();
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_EQ(heap_vector[0], 0.0);
  const test::PlantRobot robot = test::loadPlantRobot(test::robotFrames("fr3"));
  sim::MujocoPlant plant(robot.mjcf, robot.model, test::quietOptions(robot));
  before = g_allocations.load();
  const VectorX g = plant.gravityTorque(robot.home);  // makes an mjData
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_GT(g.norm(), 0.0);
}

}  // namespace
}  // namespace crisp
