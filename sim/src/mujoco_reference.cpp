#include "crisp/sim/mujoco_reference.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/model/data.hpp"

namespace crisp::sim {
namespace {

// Tolerances of the consistency checks between the MJCF and the crisp model.
constexpr double kMassTolerance = 1e-9;     // relative
constexpr double kInertiaTolerance = 1e-6;  // relative, Frobenius norm of the tensor
constexpr double kComTolerance = 1e-9;      // m
constexpr double kPoseTolerance = 1e-9;     // m, and Frobenius norm of the rotation error

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Matrix3d toMatrix(const mjtNum* row_major) { return Eigen::Map<const RowMajor3>(row_major); }
Vector3d toVector(const mjtNum* v) { return Vector3d(v[0], v[1], v[2]); }

// Inertia of a mass m at offset d, about the reference point (parallel-axis term).
Matrix3d parallelAxis(double m, const Vector3d& d) {
  return m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
}

struct Inertia {
  double mass = 0.0;
  Vector3d com = Vector3d::Zero();
  Matrix3d inertia_com = Matrix3d::Zero();
};

std::string str(const Vector3d& v) {
  std::ostringstream out;
  out.precision(10);
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

std::string str(const Matrix3d& m) {
  std::ostringstream out;
  out.precision(10);
  out << "[" << m(0, 0) << " " << m(0, 1) << " " << m(0, 2) << "; " << m(1, 1) << " " << m(1, 2)
      << "; " << m(2, 2) << "]";
  return out.str();
}

}  // namespace

struct MujocoReference::Impl {
  ~Impl() {
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("MJCF '" + path + "': " + what);
  }
  void checkSize(const Eigen::VectorXd& v, const char* what) const {
    if (v.size() != dof) {
      throw std::invalid_argument(std::string("MujocoReference: ") + what + " has " +
                                  std::to_string(v.size()) + " entries, the model has " +
                                  std::to_string(dof) + " joints");
    }
  }

  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    checkSize(q, "q");
    checkSize(qd, "qd");
    for (int i = 0; i < dof; ++i) {
      data->qpos[qpos_adr[i]] = q[i];
      data->qvel[dof_adr[i]] = qd[i];
    }
  }
  Eigen::VectorXd fromDofs(const mjtNum* v) const {
    Eigen::VectorXd out(dof);
    for (int i = 0; i < dof; ++i) out[i] = v[dof_adr[i]];
    return out;
  }
  // World pose of a MuJoCo body's frame (after mj_kinematics).
  Transform bodyWorldPose(int body) const {
    return {toMatrix(data->xmat + 9 * body), toVector(data->xpos + 3 * body)};
  }
  Transform inBase(const Transform& world) const { return base_in_world.inverse() * world; }
  Vector3d pointInBase(const mjtNum* world) const {
    return base_in_world.rotation.transpose() * (toVector(world) - base_in_world.translation);
  }
  std::string bodyName(int body) const {
    const char* name = mj_id2name(model, mjOBJ_BODY, body);
    if (name != nullptr) return name;
    std::string unnamed = "#";  // (prefix + to_string trips a GCC 12 -Wrestrict false positive)
    unnamed += std::to_string(body);
    return unnamed;
  }

  // C(q, qd) qd + g(q), MuJoCo's velocity-stage bias force.
  Eigen::VectorXd bias(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    setState(q, qd);
    mj_kinematics(model, data);
    mj_comPos(model, data);
    mj_comVel(model, data);
    mj_rne(model, data, 0, data->qfrc_bias);
    return fromDofs(data->qfrc_bias);
  }

  // Combined mass, CoM and inertia (base frame) of a moving body and the jointless bodies
  // welded to it, from MuJoCo's compiled principal axes (after mj_kinematics).
  Inertia weldedInertia(int body) const {
    Inertia out;
    Vector3d first_moment = Vector3d::Zero();
    for (int k = 1; k < model->nbody; ++k) {
      if (model->body_weldid[k] != body) continue;
      out.mass += model->body_mass[k];
      first_moment += model->body_mass[k] * pointInBase(data->xipos + 3 * k);
    }
    if (out.mass > 0.0) out.com = first_moment / out.mass;
    const Matrix3d base_rt = base_in_world.rotation.transpose();
    for (int k = 1; k < model->nbody; ++k) {
      if (model->body_weldid[k] != body) continue;
      const Matrix3d r = base_rt * toMatrix(data->ximat + 9 * k);
      const Vector3d principal = toVector(model->body_inertia + 3 * k);
      const Vector3d com = pointInBase(data->xipos + 3 * k);
      out.inertia_com += r * principal.asDiagonal() * r.transpose() +
                         parallelAxis(model->body_mass[k], com - out.com);
    }
    return out;
  }

  std::string path;
  int dof = 0;
  mjModel_* model = nullptr;
  mjData_* data = nullptr;
  std::vector<int> qpos_adr;  // per crisp joint
  std::vector<int> dof_adr;   // per crisp joint
  std::vector<int> body;      // MuJoCo body moved by each crisp joint
  Transform base_in_world;    // crisp's base frame in MuJoCo's world
  std::vector<mjtNum> scratch;
};

MujocoReference::MujocoReference(const std::string& mjcf_path, const Model& crisp_model)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = mjcf_path;
  s.dof = crisp_model.dof();

  char error[1024] = "";
  s.model = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof(error));
  if (s.model == nullptr) {
    throw std::runtime_error("MuJoCo cannot load MJCF '" + mjcf_path + "': " + error);
  }
  s.data = mj_makeData(s.model);
  // (::mjModel: inside the class the bare name is the accessor.)
  ::mjModel* m = s.model;
  ::mjData* d = s.data;
  const std::string crisp_source =
      crisp_model.source.empty() ? "the crisp model" : crisp_model.source;

  // Every MuJoCo dof must be a crisp joint, so no other motion enters the comparison.
  if (m->nv != s.dof) {
    s.fail("has " + std::to_string(m->nv) + " degrees of freedom, the crisp model (" +
           crisp_source + ") has " + std::to_string(s.dof) + " joints");
  }
  for (const Joint& joint : crisp_model.joints) {
    const int id = mj_name2id(m, mjOBJ_JOINT, joint.name.c_str());
    if (id < 0) s.fail("has no joint named '" + joint.name + "' (joint of " + crisp_source + ")");
    const int expected = joint.type == JointType::kRevolute ? mjJNT_HINGE : mjJNT_SLIDE;
    if (m->jnt_type[id] != expected) {
      s.fail("joint '" + joint.name + "' must be a " +
             (expected == mjJNT_HINGE ? "hinge" : "slide") + " joint as in " + crisp_source);
    }
    s.qpos_adr.push_back(m->jnt_qposadr[id]);
    s.dof_adr.push_back(m->jnt_dofadr[id]);
    s.body.push_back(m->jnt_bodyid[id]);
  }
  for (int i = 0; i < s.dof; ++i) {
    for (int j = 0; j < i; ++j) {
      if (s.body[i] == s.body[j]) {
        s.fail("joints '" + crisp_model.joints[j].name + "' and '" + crisp_model.joints[i].name +
               "' move the same body; crisp needs one joint per body");
      }
    }
  }

  // Pure rigid-body dynamics: no constraints (limits, contacts, friction loss), no passive
  // forces (damping, stiffness, fluid) and no actuators. Armature is a rotor inertia the
  // crisp model does not have: zero it (mj_crb adds it to M).
  m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_EQUALITY | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT |
                         mjDSBL_CONTACT | mjDSBL_PASSIVE | mjDSBL_ACTUATION;
  for (int v = 0; v < m->nv; ++v) {
    m->dof_armature[v] = 0.0;
    m->dof_damping[v] = 0.0;
    m->dof_frictionloss[v] = 0.0;
  }

  // crisp's base frame: a world-fixed body or site of that name, else MuJoCo's world.
  mj_resetData(m, d);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = 0.0;
  mj_kinematics(m, d);
  const char* base_name = crisp_model.base_frame.c_str();
  if (const int b = mj_name2id(m, mjOBJ_BODY, base_name); b >= 0) {
    if (m->body_weldid[b] != 0) {
      s.fail("base body '" + crisp_model.base_frame + "' is not fixed to the world");
    }
    s.base_in_world = s.bodyWorldPose(b);
  } else if (const int site = mj_name2id(m, mjOBJ_SITE, base_name); site >= 0) {
    if (m->body_weldid[m->site_bodyid[site]] != 0) {
      s.fail("base site '" + crisp_model.base_frame + "' is not fixed to the world");
    }
    s.base_in_world = {toMatrix(d->site_xmat + 9 * site), toVector(d->site_xpos + 3 * site)};
  }
  const Vector3d gravity_world = s.base_in_world.rotation * crisp_model.gravity;
  for (int k = 0; k < 3; ++k) m->opt.gravity[k] = gravity_world[k];

  // At q = 0: the MuJoCo body frame in crisp's joint frame (constant if both describe the
  // same rigid body), and the inertia check in the base frame.
  Data crisp_data(crisp_model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(s.dof);
  forwardKinematics(crisp_model, crisp_data, zero);
  std::vector<Transform> body_in_joint(s.dof);
  for (int i = 0; i < s.dof; ++i) {
    const Joint& joint = crisp_model.joints[i];
    const int b = s.body[i];
    const std::string body_name = s.bodyName(b);
    const Transform& joint_pose = crisp_data.joint_pose[i];
    body_in_joint[i] = joint_pose.inverse() * s.inBase(s.bodyWorldPose(b));

    const Inertia mj = s.weldedInertia(b);
    const double crisp_mass = joint.body.mass;
    const Vector3d crisp_com = joint_pose.apply(joint.body.com);
    const Matrix3d crisp_inertia =
        joint_pose.rotation * joint.body.inertia_com * joint_pose.rotation.transpose();
    std::ostringstream why;
    why.precision(12);
    if (std::abs(mj.mass - crisp_mass) > kMassTolerance * std::abs(crisp_mass)) {
      why << "mass " << mj.mass << " differs from the crisp model's " << crisp_mass;
    } else if ((mj.com - crisp_com).norm() > kComTolerance) {
      why << "centre of mass (base frame, q = 0) " << str(mj.com)
          << " differs from the crisp model's " << str(crisp_com);
    } else if ((mj.inertia_com - crisp_inertia).norm() > kInertiaTolerance * crisp_inertia.norm()) {
      why << "inertia about the CoM (base axes, q = 0) " << str(mj.inertia_com)
          << " differs from the crisp model's " << str(crisp_inertia) << " (relative error "
          << (mj.inertia_com - crisp_inertia).norm() / crisp_inertia.norm() << ")";
    }
    if (!why.str().empty()) {
      s.fail("body '" + body_name + "' (joint '" + joint.name + "'): " + why.str() + " (" +
             crisp_source + ": link '" + joint.child_link + "' and its fixed children)");
    }
  }

  // The relation must stay rigid when the joints move (same axes, signs and placements).
  Eigen::VectorXd q_test(s.dof);
  for (int i = 0; i < s.dof; ++i) q_test[i] = (i % 2 == 0 ? 1.0 : -1.0) * (0.3 + 0.11 * i);
  forwardKinematics(crisp_model, crisp_data, q_test);
  s.setState(q_test, zero);
  mj_kinematics(m, d);
  for (int i = 0; i < s.dof; ++i) {
    const Transform expected = crisp_data.joint_pose[i] * body_in_joint[i];
    const Transform actual = s.inBase(s.bodyWorldPose(s.body[i]));
    const double position_error = (expected.translation - actual.translation).norm();
    const double rotation_error = (expected.rotation - actual.rotation).norm();
    if (position_error > kPoseTolerance || rotation_error > kPoseTolerance) {
      std::ostringstream why;
      why << "body '" << s.bodyName(s.body[i]) << "' does not move rigidly with "
          << "joint '" << crisp_model.joints[i].name << "' of " << crisp_source
          << " (kinematics differ: position error " << position_error << " m, rotation error "
          << rotation_error << ")";
      s.fail(why.str());
    }
  }

  // MuJoCo's own diagonalisation of a full inertia tensor stops early (~3e-8 in M): replace
  // each moving body's inertia by crisp's (checked equal above), diagonalised in double
  // precision and expressed in MuJoCo's body frame. Welded jointless bodies are folded in.
  for (int i = 0; i < s.dof; ++i) {
    const BodyInertia& body = crisp_model.joints[i].body;
    const Transform joint_in_body = body_in_joint[i].inverse();
    const Matrix3d inertia =
        joint_in_body.rotation * body.inertia_com * joint_in_body.rotation.transpose();
    Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(inertia);
    Matrix3d axes = eigen.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
    const Eigen::Quaterniond quat(axes);
    const Vector3d com = joint_in_body.apply(body.com);
    const int b = s.body[i];
    for (int k = 1; k < m->nbody; ++k) {
      if (k != b && m->body_weldid[k] == b) {
        m->body_mass[k] = 0.0;
        for (int c = 0; c < 3; ++c) m->body_inertia[3 * k + c] = 0.0;
      }
    }
    m->body_mass[b] = body.mass;
    for (int c = 0; c < 3; ++c) {
      m->body_ipos[3 * b + c] = com[c];
      m->body_inertia[3 * b + c] = eigen.eigenvalues()[c];
    }
    m->body_iquat[4 * b + 0] = quat.w();
    m->body_iquat[4 * b + 1] = quat.x();
    m->body_iquat[4 * b + 2] = quat.y();
    m->body_iquat[4 * b + 3] = quat.z();
  }
  // Keep the subtree masses (used for the subtree CoMs) consistent with the new masses.
  for (int k = 0; k < m->nbody; ++k) m->body_subtreemass[k] = m->body_mass[k];
  for (int k = m->nbody - 1; k > 0; --k) {
    m->body_subtreemass[m->body_parentid[k]] += m->body_subtreemass[k];
  }

  s.scratch.resize(static_cast<size_t>(6 * m->nv + m->nv * m->nv));
  mj_resetData(m, d);
}

MujocoReference::~MujocoReference() = default;

Eigen::VectorXd MujocoReference::inverseDynamics(const Eigen::VectorXd& q,
                                                 const Eigen::VectorXd& qd,
                                                 const Eigen::VectorXd& qdd) {
  Impl& s = *impl_;
  s.setState(q, qd);
  s.checkSize(qdd, "qdd");
  for (int i = 0; i < s.dof; ++i) s.data->qacc[s.dof_adr[i]] = qdd[i];
  // With passive and constraint forces disabled, qfrc_inverse = M qacc + qfrc_bias.
  mj_inverse(s.model, s.data);
  return s.fromDofs(s.data->qfrc_inverse);
}

Eigen::VectorXd MujocoReference::gravity(const Eigen::VectorXd& q) {
  return impl_->bias(q, Eigen::VectorXd::Zero(impl_->dof));
}

Eigen::VectorXd MujocoReference::coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const Eigen::VectorXd full = impl_->bias(q, qd);
  return full - gravity(q);
}

Eigen::MatrixXd MujocoReference::massMatrix(const Eigen::VectorXd& q) {
  Impl& s = *impl_;
  s.setState(q, Eigen::VectorXd::Zero(s.dof));
  mj_kinematics(s.model, s.data);
  mj_comPos(s.model, s.data);
  mj_crb(s.model, s.data);
  const int nv = s.model->nv;
  mjtNum* dense = s.scratch.data();
  mj_fullM(s.model, dense, s.data->qM);
  Eigen::MatrixXd mass(s.dof, s.dof);
  for (int i = 0; i < s.dof; ++i) {
    for (int j = 0; j < s.dof; ++j) mass(i, j) = dense[s.dof_adr[i] * nv + s.dof_adr[j]];
  }
  return mass;
}

Eigen::VectorXd MujocoReference::forwardDynamics(const Eigen::VectorXd& q,
                                                 const Eigen::VectorXd& qd,
                                                 const Eigen::VectorXd& tau) {
  Impl& s = *impl_;
  s.setState(q, qd);
  s.checkSize(tau, "tau");
  for (int i = 0; i < s.dof; ++i) s.data->qfrc_applied[s.dof_adr[i]] = tau[i];
  mj_forward(s.model, s.data);
  const Eigen::VectorXd qdd = s.fromDofs(s.data->qacc);
  for (int v = 0; v < s.model->nv; ++v) s.data->qfrc_applied[v] = 0.0;
  return qdd;
}

Transform MujocoReference::framePose(const Eigen::VectorXd& q, const std::string& frame) {
  Impl& s = *impl_;
  s.setState(q, Eigen::VectorXd::Zero(s.dof));
  mj_kinematics(s.model, s.data);
  if (const int b = mj_name2id(s.model, mjOBJ_BODY, frame.c_str()); b >= 0) {
    return s.inBase(s.bodyWorldPose(b));
  }
  if (const int site = mj_name2id(s.model, mjOBJ_SITE, frame.c_str()); site >= 0) {
    return s.inBase(
        {toMatrix(s.data->site_xmat + 9 * site), toVector(s.data->site_xpos + 3 * site)});
  }
  throw std::invalid_argument("MJCF '" + s.path + "' has no body or site named '" + frame + "'");
}

Eigen::Matrix<double, 6, Eigen::Dynamic> MujocoReference::jacobian(const Eigen::VectorXd& q,
                                                                   const std::string& frame) {
  Impl& s = *impl_;
  s.setState(q, Eigen::VectorXd::Zero(s.dof));
  mj_kinematics(s.model, s.data);
  mj_comPos(s.model, s.data);  // mj_jac uses the dof axes (cdof) of this stage
  const int nv = s.model->nv;
  mjtNum* linear = s.scratch.data();
  mjtNum* angular = linear + 3 * nv;
  if (const int b = mj_name2id(s.model, mjOBJ_BODY, frame.c_str()); b >= 0) {
    mj_jacBody(s.model, s.data, linear, angular, b);
  } else if (const int site = mj_name2id(s.model, mjOBJ_SITE, frame.c_str()); site >= 0) {
    mj_jacSite(s.model, s.data, linear, angular, site);
  } else {
    throw std::invalid_argument("MJCF '" + s.path + "' has no body or site named '" + frame + "'");
  }
  const Matrix3d world_to_base = s.base_in_world.rotation.transpose();
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac(6, s.dof);
  for (int i = 0; i < s.dof; ++i) {
    const int v = s.dof_adr[i];
    jac.col(i).head<3>() = world_to_base * Vector3d(linear[v], linear[nv + v], linear[2 * nv + v]);
    jac.col(i).tail<3>() =
        world_to_base * Vector3d(angular[v], angular[nv + v], angular[2 * nv + v]);
  }
  return jac;
}

bool MujocoReference::hasFrame(const std::string& frame) const {
  return mj_name2id(impl_->model, mjOBJ_BODY, frame.c_str()) >= 0 ||
         mj_name2id(impl_->model, mjOBJ_SITE, frame.c_str()) >= 0;
}

mjModel_* MujocoReference::mjModel() const { return impl_->model; }
mjData_* MujocoReference::mjData() const { return impl_->data; }

void MujocoReference::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  impl_->setState(q, qd);
}

}  // namespace crisp::sim
