// The simulator's cameras (sim/src/camera_renderer.cpp): a known scene gives a known picture.
// The table-cube scene of fr3 and panda: the cube's red where its projection says, the image
// changes when the arm moves and is the same for the same record, the wrist camera sees the
// fingers, a camera the MJCF lacks is refused by name. Small images (CI renders in software).
// CRISP_CAMERA_PNG_DIR=DIR writes the pictures there as PNG, to look at them.
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdlib>

#include "crisp/sim/camera_renderer.hpp"
#include "plant_test_support.hpp"
#include "png_file.hpp"

namespace crisp {
namespace {

using sim::CameraRenderer;
using sim::MujocoPlant;
using sim::PlantOptions;
using sim::RenderCamera;

constexpr int kWidth = 160;
constexpr int kHeight = 120;

struct Scene {
  test::PlantRobot robot;
  std::unique_ptr<MujocoPlant> plant;
};

Scene tableCube(const std::string& name) {
  Scene s{test::loadPlantRobot(test::robotFrames(name)), nullptr};
  PlantOptions options = test::quietOptions(s.robot);
  options.scene = "table-cube";
  options.gripper_joints = {name + "_finger_joint1", name + "_finger_joint2"};
  s.plant = std::make_unique<MujocoPlant>(s.robot.mjcf, s.robot.model, options);
  return s;
}

// What the loop would record of the plant's state now.
loop::TickRecord recordOf(MujocoPlant& plant) {
  loop::BackendState state;
  plant.read(state);
  loop::TickRecord r;
  r.dof = static_cast<std::int32_t>(state.q.size());
  for (int i = 0; i < r.dof; ++i) r.q[i] = state.q[i];
  if (state.gripper.present) {
    r.flags |= loop::kLoopFlagGripper;
    r.gripper_opening = state.gripper.opening;
  }
  if (state.has_object) {
    r.flags |= loop::kLoopFlagObject;
    loop::copyPose(state.object_pose, r.object_position, r.object_quaternion);
  }
  return r;
}

std::vector<std::uint8_t> render(CameraRenderer& renderer, const loop::TickRecord& record,
                                 std::size_t camera = 0) {
  const RenderCamera& c = renderer.cameras()[camera];
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3) * c.width * c.height);
  renderer.pose(record);
  EXPECT_TRUE(renderer.render(camera, rgb.data()));
  if (const char* dir = std::getenv("CRISP_CAMERA_PNG_DIR"); dir != nullptr) {
    static int count = 0;
    test::writePng(std::string(dir) + "/" + c.name + "_" + std::to_string(count++) + ".png",
                   rgb.data(), c.width, c.height);
  }
  return rgb;
}

// The pixel (column, row from the top) where a world point appears in a camera of the plant's
// model, from the camera's pose and fovy (MuJoCo's pinhole: looking along -z, y up).
std::array<double, 2> project(const MujocoPlant& plant, const std::string& camera,
                              const Vector3d& world, int width, int height) {
  const mjModel* m = plant.mjModel();
  const mjData* d = plant.mjData();
  const int id = mj_name2id(m, mjOBJ_CAMERA, camera.c_str());
  const Vector3d position(d->cam_xpos[3 * id], d->cam_xpos[3 * id + 1], d->cam_xpos[3 * id + 2]);
  Matrix3d rotation;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rotation(r, c) = d->cam_xmat[9 * id + 3 * r + c];
  const Vector3d p = rotation.transpose() * (world - position);
  const double f = 0.5 * height / std::tan(0.5 * m->cam_fovy[id] * M_PI / 180.0);
  return {0.5 * width + f * p.x() / -p.z(), 0.5 * height - f * p.y() / -p.z()};
}

const std::uint8_t* pixel(const std::vector<std::uint8_t>& rgb, const std::array<double, 2>& at,
                          int width) {
  return rgb.data() + 3 * (width * static_cast<int>(at[1]) + static_cast<int>(at[0]));
}

bool reddish(const std::uint8_t* p) { return p[0] > p[1] + 60 && p[0] > p[2] + 60; }

int differingPixels(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int count = 0;
  for (std::size_t i = 0; i < a.size(); i += 3)
    if (std::abs(a[i] - b[i]) + std::abs(a[i + 1] - b[i + 1]) + std::abs(a[i + 2] - b[i + 2]) > 30)
      ++count;
  return count;
}

TEST(CameraRenderer, TheFixedCamerasSeeTheCubeWhereItsProjectionSays) {
  for (const char* name : {"fr3", "panda"}) {
    Scene s = tableCube(name);
    CameraRenderer renderer(*s.plant, {{"front", kWidth, kHeight}, {"side", kWidth, kHeight}});
    const loop::TickRecord record = recordOf(*s.plant);
    const Transform world_from_base = s.plant->qposLayout().base_in_world;
    const Vector3d cube = world_from_base.apply(s.plant->objectPose()->translation);
    for (std::size_t camera = 0; camera < 2; ++camera) {
      const std::vector<std::uint8_t> rgb = render(renderer, record, camera);
      const std::string cam = renderer.cameras()[camera].name;
      const auto at = project(*s.plant, cam, cube, kWidth, kHeight);
      ASSERT_GT(at[0], 0.0) << name << " " << cam;
      ASSERT_LT(at[0], kWidth) << name << " " << cam;
      ASSERT_GT(at[1], 0.0) << name << " " << cam;
      ASSERT_LT(at[1], kHeight) << name << " " << cam;
      const std::uint8_t* p = pixel(rgb, at, kWidth);
      EXPECT_TRUE(reddish(p)) << name << " " << cam << " at (" << at[0] << ", " << at[1]
                              << "): rgb " << int(p[0]) << " " << int(p[1]) << " " << int(p[2]);
      // The table's top 12 cm to the cube's right in the picture is not red.
      const mjData* d = s.plant->mjData();
      const int id = mj_name2id(s.plant->mjModel(), mjOBJ_CAMERA, cam.c_str());
      const Vector3d right(d->cam_xmat[9 * id], d->cam_xmat[9 * id + 3], d->cam_xmat[9 * id + 6]);
      const Vector3d beside = cube + 0.12 * right - Vector3d(0.0, 0.0, 0.02);
      EXPECT_FALSE(reddish(pixel(rgb, project(*s.plant, cam, beside, kWidth, kHeight), kWidth)))
          << name << " " << cam;
    }
  }
}

TEST(CameraRenderer, TheImageIsTheRecordsAndChangesWhenTheArmMoves) {
  Scene s = tableCube("fr3");
  CameraRenderer renderer(*s.plant, {{"front", kWidth, kHeight}});
  loop::TickRecord record = recordOf(*s.plant);
  const std::vector<std::uint8_t> home = render(renderer, record);
  loop::TickRecord moved = record;
  moved.q[0] += 0.4;  // joint 1 swings the arm sideways
  const std::vector<std::uint8_t> swung = render(renderer, moved);
  EXPECT_GT(differingPixels(home, swung), kWidth * kHeight / 50);
  EXPECT_EQ(render(renderer, record), home);  // the same record, the same picture
}

TEST(CameraRenderer, TheWristCameraSeesTheFingers) {
  Scene s = tableCube("fr3");
  CameraRenderer renderer(*s.plant, {{"wrist", kWidth, kHeight}});
  loop::TickRecord record = recordOf(*s.plant);
  const mjModel* m = s.plant->mjModel();
  const mjData* d = s.plant->mjData();
  for (const char* pad : {"fr3_leftfinger_pad", "fr3_rightfinger_pad"}) {
    const int g = mj_name2id(m, mjOBJ_GEOM, pad);
    const Vector3d centre(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
    const auto at = project(*s.plant, "wrist", centre, kWidth, kHeight);
    const std::vector<std::uint8_t> rgb = render(renderer, record);
    ASSERT_GT(at[1], 0.5 * kHeight) << pad << ": the fingers are in the lower half";
    ASSERT_LT(at[1], kHeight) << pad;
    const std::uint8_t* p = pixel(rgb, at, kWidth);
    EXPECT_LT(p[0] + p[1] + p[2], 3 * 110)
        << pad << ": the dark pad, rgb " << int(p[0]) << " " << int(p[1]) << " " << int(p[2]);
  }
  // Opening the fingers changes the picture.
  loop::TickRecord open = record, closed = record;
  open.gripper_opening = 0.08;
  closed.gripper_opening = 0.0;
  EXPECT_GT(differingPixels(render(renderer, open), render(renderer, closed)),
            kWidth * kHeight / 50);
}

TEST(CameraRenderer, ACameraTheMjcfLacksIsRefusedByName) {
  Scene s = tableCube("fr3");
  try {
    CameraRenderer renderer(*s.plant, {{"eye", 64, 48}});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fr3.xml' has no <camera name=\"eye\"> (its cameras: "
                                         "front, side, wrist)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace crisp
