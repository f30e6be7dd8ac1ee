#include "crisp/sim/camera_renderer.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "crisp/sim/offscreen_gl.hpp"

namespace crisp::sim {
namespace {

// Geoms in a scene of two arms, a table and a cube with room to spare.
constexpr int kMaxSceneGeoms = 2000;

std::string cameraNames(const mjModel* m) {
  std::string names;
  for (int i = 0; i < m->ncam; ++i)
    names += (names.empty() ? "" : ", ") + std::string(mj_id2name(m, mjOBJ_CAMERA, i));
  return names.empty() ? "none" : names;
}

}  // namespace

struct CameraRenderer::Impl {
  ~Impl() {
    if (gl && gl->makeCurrent()) mjr_freeContext(&context);
    mjv_freeScene(&scene);
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }

  std::vector<RenderCamera> cameras;
  std::vector<int> camera_ids;
  QposLayout layout;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjvOption option;
  mjvScene scene;
  mjvCamera camera;
  mjrContext context;
  std::unique_ptr<OffscreenGl> gl;
  std::vector<std::uint8_t> bottom_up;  // mjr_readPixels' rows, bottom first
};

CameraRenderer::CameraRenderer(const MujocoPlant& plant, const std::vector<RenderCamera>& cameras)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  mjv_defaultScene(&s.scene);
  mjr_defaultContext(&s.context);
  s.cameras = cameras;
  s.layout = plant.qposLayout();
  s.m = mj_copyModel(nullptr, plant.mjModel());
  if (s.m == nullptr) throw std::runtime_error("cameras: cannot copy the MuJoCo model");
  int width = 1, height = 1;
  for (const RenderCamera& c : cameras) {
    const int id = mj_name2id(s.m, mjOBJ_CAMERA, c.name.c_str());
    if (id < 0)
      throw std::runtime_error("MJCF '" + plant.mjcfPath() + "' has no <camera name=\"" + c.name +
                               "\"> (its cameras: " + cameraNames(s.m) + ")");
    if (c.width <= 0 || c.height <= 0)
      throw std::invalid_argument("camera '" + c.name + "': the size must be positive");
    s.camera_ids.push_back(id);
    width = std::max(width, c.width);
    height = std::max(height, c.height);
  }
  // The offscreen buffer holds the largest camera; smaller ones use its lower-left corner.
  s.m->vis.global.offwidth = width;
  s.m->vis.global.offheight = height;
  // The shadow map sized for the image: MuJoCo's 4096 x 4096 is drawn for every frame, and on
  // llvmpipe it cost more than the image itself (a 224x224 frame: 40 ms with it, 15 ms with 512,
  // 8 ms without shadows; crisp bench cameras). Twice the image's largest side still draws the
  // arm's and the cube's shadows crisp at that size.
  int shadow = 512;
  while (shadow < 2 * std::max(width, height) && shadow < s.m->vis.quality.shadowsize) shadow *= 2;
  s.m->vis.quality.shadowsize = std::min(shadow, s.m->vis.quality.shadowsize);
  s.bottom_up.resize(static_cast<std::size_t>(3) * width * height);
  s.d = mj_makeData(s.m);
  if (s.d == nullptr) throw std::runtime_error("cameras: cannot allocate MuJoCo data");
  mjv_defaultOption(&s.option);
  // What a real camera sees: no sites (frames' markers).
  for (mjtByte& group : s.option.sitegroup) group = 0;
  mjv_defaultCamera(&s.camera);
  s.camera.type = mjCAMERA_FIXED;
  mjv_makeScene(s.m, &s.scene, kMaxSceneGeoms);
  s.gl = std::make_unique<OffscreenGl>();
  mjr_makeContext(s.m, &s.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &s.context);
  if (s.context.currentBuffer != mjFB_OFFSCREEN)
    throw std::runtime_error("cameras: MuJoCo has no offscreen framebuffer in this GL context");
  // The thread that renders takes the context over.
  s.gl->release();
  mj_forward(s.m, s.d);
}

CameraRenderer::~CameraRenderer() = default;

const std::vector<RenderCamera>& CameraRenderer::cameras() const noexcept { return impl_->cameras; }

double CameraRenderer::fovyDegrees(std::size_t camera) const noexcept {
  return impl_->m->cam_fovy[impl_->camera_ids[camera]];
}

void CameraRenderer::pose(const loop::TickRecord& record) noexcept {
  Impl& s = *impl_;
  mjtNum* qpos = s.d->qpos;
  std::memcpy(qpos, s.m->qpos0, sizeof(mjtNum) * s.m->nq);
  const int dof = std::min<int>(record.dof, static_cast<int>(s.layout.arm.size()));
  for (int i = 0; i < dof; ++i) qpos[s.layout.arm[i]] = record.q[i];
  if ((record.flags & loop::kLoopFlagGripper) != 0 && !s.layout.fingers.empty()) {
    const double share = record.gripper_opening / static_cast<double>(s.layout.fingers.size());
    for (std::size_t f = 0; f < s.layout.fingers.size(); ++f) {
      const auto& range = s.layout.finger_range[f];
      qpos[s.layout.fingers[f]] =
          range[0] <= range[1] ? std::clamp(share, range[0], range[1]) : share;
    }
  }
  if ((record.flags & loop::kLoopFlagObject) != 0 && s.layout.cube >= 0) {
    const Eigen::Quaterniond local(record.object_quaternion[3], record.object_quaternion[0],
                                   record.object_quaternion[1], record.object_quaternion[2]);
    const Transform world = s.layout.base_in_world *
                            Transform{local.normalized().toRotationMatrix(),
                                      Vector3d(record.object_position[0], record.object_position[1],
                                               record.object_position[2])};
    const Eigen::Quaterniond q(world.rotation);
    mjtNum* cube = qpos + s.layout.cube;
    for (int k = 0; k < 3; ++k) cube[k] = world.translation[k];
    cube[3] = q.w();
    cube[4] = q.x();
    cube[5] = q.y();
    cube[6] = q.z();
  }
  // The position stage alone: bodies, geoms, cameras and lights where this state puts them.
  mj_kinematics(s.m, s.d);
  mj_comPos(s.m, s.d);
  mj_camlight(s.m, s.d);
}

bool CameraRenderer::render(std::size_t camera, std::uint8_t* rgb) noexcept {
  Impl& s = *impl_;
  if (camera >= s.cameras.size() || !s.gl->makeCurrent()) return false;
  const RenderCamera& c = s.cameras[camera];
  s.camera.fixedcamid = s.camera_ids[camera];
  mjv_updateScene(s.m, s.d, &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  const mjrRect viewport = {0, 0, c.width, c.height};
  mjr_render(viewport, &s.scene, &s.context);
  mjr_readPixels(s.bottom_up.data(), nullptr, viewport, &s.context);
  const std::size_t row = static_cast<std::size_t>(3) * c.width;
  for (int y = 0; y < c.height; ++y)
    std::memcpy(rgb + row * y, s.bottom_up.data() + row * (c.height - 1 - y), row);
  return true;
}

void CameraRenderer::release() noexcept { impl_->gl->release(); }

}  // namespace crisp::sim
