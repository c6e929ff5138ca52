// Integration helpers (integrate.h); the integrators are in step.cc (FinishStep).

#include "manikin/sim/integrate.h"

#include "manikin/core/rotation.h"

namespace manikin::sim {

namespace {

// d/dt of a unit quaternion q (w x y z) turning with angular velocity w in its own frame:
// dq/dt = 1/2 q (x) (0, w).
Eigen::Vector4d QuaternionRate(const double* q, const Eigen::Vector3d& w) {
  const Eigen::Quaterniond Q(q[0], q[1], q[2], q[3]);
  const Eigen::Quaterniond d = Q * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
  return 0.5 * Eigen::Vector4d(d.w(), d.x(), d.y(), d.z());
}

}  // namespace

void ZeroLockedVelocities(const Model& m, const std::vector<bool>& locked, Eigen::VectorXd& v) {
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    const JointIndex j = m.link_joint[i];
    if (j >= 0 && j < static_cast<int>(locked.size()) && locked[j]) {
      v.segment(m.link_v[i], PrimitiveNv(m.link_primitive[i])).setZero();
    }
  }
}

void PositionDerivative(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                        Eigen::VectorXd& qd) {
  qd.setZero(m.nq);
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    const int iq = m.link_q[i], iv = m.link_v[i];
    switch (m.link_primitive[i]) {
      case Primitive::kFixed:
        break;
      case Primitive::kSpherical:
        qd.segment<4>(iq) = QuaternionRate(q.data() + iq, v.segment<3>(iv));
        break;
      case Primitive::kFree: {
        const Eigen::Quaterniond Q(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6]);
        // d is in the input frame; the linear velocity is in the link frame.
        qd.segment<3>(iq) = Q.normalized().toRotationMatrix() * v.segment<3>(iv + 3);
        qd.segment<4>(iq + 3) = QuaternionRate(q.data() + iq + 3, v.segment<3>(iv));
        break;
      }
      default:
        qd[iq] = v[iv];
    }
  }
}

void IntegratePositions(const Model& m, const Eigen::VectorXd& v, double dt, Eigen::VectorXd& q) {
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    const int iq = m.link_q[i], iv = m.link_v[i];
    auto turn = [&](int at, const Eigen::Vector3d& w) {
      // Not turning (a locked joint, or at rest): the quaternion stays as it is.
      if (w.isZero(0.0)) return;
      Eigen::Quaterniond Q(q[at], q[at + 1], q[at + 2], q[at + 3]);
      Q = (Q * QuaternionFromRotationVector(w * dt)).normalized();
      q.segment<4>(at) << Q.w(), Q.x(), Q.y(), Q.z();
    };
    switch (m.link_primitive[i]) {
      case Primitive::kFixed:
        break;
      case Primitive::kSpherical:
        turn(iq, v.segment<3>(iv));
        break;
      case Primitive::kFree: {
        const Eigen::Quaterniond Q(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6]);
        q.segment<3>(iq) += dt * (Q.normalized().toRotationMatrix() * v.segment<3>(iv + 3));
        turn(iq + 3, v.segment<3>(iv));
        break;
      }
      default:
        q[iq] += dt * v[iv];
    }
  }
}

void NormalizeQuaternions(const Model& m, Eigen::VectorXd& q) {
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    int at = -1;
    if (m.link_primitive[i] == Primitive::kSpherical) at = m.link_q[i];
    if (m.link_primitive[i] == Primitive::kFree) at = m.link_q[i] + 3;
    if (at >= 0) q.segment<4>(at).normalize();
  }
}

}  // namespace manikin::sim
