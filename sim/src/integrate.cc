#include "manikin/sim/integrate.h"

namespace manikin::sim {

namespace {

// Zeroes the velocities of locked joints, which stay rigid until unlocked.
void ZeroLocked(const Model& m, const State& s, Eigen::VectorXd& v) {
  ZeroLockedVelocities(m, s.locked, v);
}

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

Eigen::VectorXd CalcAccelerations(const Model& m, const State& s, Kinematics& kin) {
  ForwardKinematics(m, s, kin);
  std::vector<Vector6d> f_ext;
  CalcFieldForces(m, kin, s.time, f_ext);
  return ForwardDynamics(m, s, kin, Eigen::VectorXd::Zero(m.nv), f_ext);
}

Eigen::VectorXd PositionDerivative(const Model& m, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& v) {
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(m.nq);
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
  return qd;
}

void IntegratePositions(const Model& m, const Eigen::VectorXd& v, double dt, Eigen::VectorXd& q) {
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    const int iq = m.link_q[i], iv = m.link_v[i];
    auto turn = [&](int at, const Eigen::Vector3d& w) {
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

void StepEuler(const Model& m, State& s, double dt, Kinematics& kin) {
  const Eigen::VectorXd qdd = CalcAccelerations(m, s, kin);
  s.v += dt * qdd;
  ZeroLocked(m, s, s.v);
  IntegratePositions(m, s.v, dt, s.q);
  s.time += dt;
}

void StepRungeKutta4(const Model& m, State& s, double dt, Kinematics& kin) {
  const State s0 = s;
  auto stage = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t,
                   Eigen::VectorXd& dq, Eigen::VectorXd& dv) {
    State x = s0;
    x.q = q;
    NormalizeQuaternions(m, x.q);
    x.v = v;
    x.time = t;
    dv = CalcAccelerations(m, x, kin);
    ZeroLocked(m, x, dv);
    dq = PositionDerivative(m, x.q, v);
  };
  Eigen::VectorXd dq1, dv1, dq2, dv2, dq3, dv3, dq4, dv4;
  stage(s0.q, s0.v, s0.time, dq1, dv1);
  stage(s0.q + 0.5 * dt * dq1, s0.v + 0.5 * dt * dv1, s0.time + 0.5 * dt, dq2, dv2);
  stage(s0.q + 0.5 * dt * dq2, s0.v + 0.5 * dt * dv2, s0.time + 0.5 * dt, dq3, dv3);
  stage(s0.q + dt * dq3, s0.v + dt * dv3, s0.time + dt, dq4, dv4);
  s.q = s0.q + dt / 6.0 * (dq1 + 2 * dq2 + 2 * dq3 + dq4);
  s.v = s0.v + dt / 6.0 * (dv1 + 2 * dv2 + 2 * dv3 + dv4);
  NormalizeQuaternions(m, s.q);
  ZeroLocked(m, s, s.v);
  s.time = s0.time + dt;
}

}  // namespace manikin::sim
