#pragma once
// Models built in code for the solver tests: random trees of every primitive, chains,
// pendulums.

#include <random>

#include "manikin/sim/dynamics.h"
#include "manikin/sim/model.h"

namespace manikin::sim::testing {

inline Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

inline Eigen::Vector3d RandomVector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// A physically valid inertia about the mass centre: R diag(principal) R^T with the
// principal moments of a box of random size.
inline Eigen::Matrix3d RandomInertia(std::mt19937& rng, double mass) {
  std::uniform_real_distribution<double> u(0.05, 0.4);
  const double a = u(rng), b = u(rng), c = u(rng);
  const Eigen::Vector3d p(mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12,
                          mass * (a * a + b * b) / 12);
  const Eigen::Matrix3d R = RandomRotation(rng);
  return R * p.asDiagonal() * R.transpose();
}

// A random tree of `n` links with random primitives (every kind), each carrying a body.
inline Model RandomTree(std::mt19937& rng, int n, bool with_free_root = true) {
  Model m;
  const Primitive kinds[] = {Primitive::kRevoluteX,  Primitive::kRevoluteY,  Primitive::kRevoluteZ,
                             Primitive::kPrismaticX, Primitive::kPrismaticY, Primitive::kPrismaticZ,
                             Primitive::kSpherical,  Primitive::kFree,       Primitive::kFixed};
  for (int i = 0; i < n; ++i) {
    const LinkIndex parent = i == 0 ? kWorld : static_cast<LinkIndex>(rng() % i);
    const Primitive p =
        i == 0 && with_free_root ? Primitive::kFree : kinds[rng() % std::size(kinds)];
    m.joint_name.push_back("J" + std::to_string(i));
    const LinkIndex l = m.AddLink(
        parent, p, SpatialTransform::FromPose(RandomRotation(rng), RandomVector(rng, 0.3)), i);
    std::uniform_real_distribution<double> mass(0.5, 5.0);
    const double mi = mass(rng);
    m.AddBody("B" + std::to_string(i), l,
              SpatialTransform::FromPose(RandomRotation(rng), RandomVector(rng, 0.1)), mi,
              RandomVector(rng, 0.1), RandomInertia(rng, mi));
  }
  m.ResetInitialState();
  return m;
}

// A random state: random unit quaternions, random joint values and velocities.
inline State RandomState(const Model& m, std::mt19937& rng) {
  State s = MakeInitialState(m);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < m.nq; ++i) s.q[i] = u(rng);
  for (int i = 0; i < m.nv; ++i) s.v[i] = 2 * u(rng);
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    int at = -1;
    if (m.link_primitive[i] == Primitive::kSpherical) at = m.link_q[i];
    if (m.link_primitive[i] == Primitive::kFree) at = m.link_q[i] + 3;
    if (at >= 0) s.q.segment<4>(at).normalize();
  }
  return s;
}

// Adds gravity g [m/s^2] (a vector in the reference space) acting on every link.
inline void AddGravity(Model& m, const Eigen::Vector3d& g) {
  AccelerationField f;
  f.constant = g;
  f.on_link.assign(m.nlink(), true);
  m.fields.push_back(f);
}

}  // namespace manikin::sim::testing
