// The tree: bodies and joints, the control element, initial joint positions and velocities.

#include <algorithm>
#include <cstdio>

#include "compile_context.h"

namespace manikin::sim::compile_detail {

std::optional<Frame> Compiler::FrameOf(ElementIndex owner, std::string_view mb,
                                       std::string_view ref) {
  if (const ElementIndex c = ix_.FindChild(owner, mb); c != kNoElement) {
    Frame f;
    f.body = Ref(ix_, c, "BODY", kRefBody);
    if (f.body == kNoElement) return std::nullopt;
    f.p = Vec3(ix_, c, "POS");
    f.R = CompileOrientation(ix_, Ref(ix_, c, "ORIENT", kRefOrientation));
    return f;
  }
  if (ref.empty()) return std::nullopt;
  if (const ElementIndex c = ix_.FindChild(owner, ref); c != kNoElement) {
    // Offset inside the named coordinate system (or the reference space).
    Frame local;
    local.p = Vec3(ix_, c, "POS");
    local.R = CompileOrientation(ix_, Ref(ix_, c, "ORIENT", kRefOrientation));
    const ElementIndex cs = Ref(ix_, c, "CRDSYS_REF", kRefCrdsys);
    if (cs == kNoElement) return local;
    Frame base;
    if (ix_.at(cs).node->name == "CRDSYS_OBJECT.MB") {
      base.body = Ref(ix_, cs, "BODY", kRefBody);
      if (base.body == kNoElement) return std::nullopt;
    }
    base.p = Vec3(ix_, cs, "POS");
    base.R = CompileOrientation(ix_, Ref(ix_, cs, "ORIENT", kRefOrientation));
    local.body = base.body;
    local.p = base.p + base.R * local.p;
    local.R = base.R * local.R;
    return local;
  }
  return std::nullopt;
}

void Compiler::CollectJoints() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    const std::string& tag = ix_.at(e).node->name;
    if (tag == "BODY.RIGID") bodies_.push_back(e);
    if (FindJointType(tag) == nullptr) continue;
    const auto parent = FrameOf(e, "CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_1.REF");
    const auto child = FrameOf(e, "CRDSYS_OBJECT_2.MB", "");
    if (!parent || !child) {
      diag_.Error(ix_.Loc(e), ix_.Describe(e) +
                                  " cannot be compiled: its coordinate systems do "
                                  "not resolve (see manikin-check)");
      continue;
    }
    if (joint_of_child_.count(child->body)) {
      diag_.Error(ix_.Loc(e), ix_.Describe(e) + ": " + ix_.Describe(child->body) +
                                  " already hangs from another joint; closed loops are not "
                                  "supported yet");
      continue;
    }
    joint_of_child_[child->body] = static_cast<int>(joints_.size());
    joints_.push_back({e, *parent, *child});
  }
}

void Compiler::BuildTree() {
  // Breadth first from the reference space, so parents come before children.
  std::map<ElementIndex, std::vector<int>> children;  // parent body -> joints
  for (int j = 0; j < static_cast<int>(joints_.size()); ++j)
    children[joints_[j].parent.body].push_back(j);
  std::deque<ElementIndex> queue = {kNoElement};
  while (!queue.empty()) {
    const ElementIndex parent_body = queue.front();
    queue.pop_front();
    for (int j : children[parent_body]) {
      AddJoint(joints_[j]);
      queue.push_back(joints_[j].child.body);
    }
  }
  for (ElementIndex b : bodies_) {
    if (!body_index_.count(b)) {
      diag_.Error(ix_.Loc(b), ix_.Describe(b) +
                                  " does not connect to the reference space and "
                                  "cannot be simulated");
    }
  }
  model_.ResetInitialState();
}

void Compiler::AddJoint(const JointInfo& j) {
  const JointIndex ji = model_.njoint();
  const Node& n = *ix_.at(j.element).node;
  model_.joint_name.emplace_back(Trim(n.Value("NAME")));
  model_.joint_path.push_back(ix_.Path(j.element));
  const JointTypeInfo& type = *FindJointType(n.name);  // CollectJoints took joints only
  model_.joint_type.push_back(type.type);
  model_.joint_loc.push_back(ix_.Loc(j.element));
  joint_index_[j.element] = ji;

  // X_tree of the first primitive: parent link frame -> J1.
  const SpatialTransform X_J1_parentbody = SpatialTransform::FromPose(j.parent.R, j.parent.p);
  LinkIndex parent_link = kWorld;
  SpatialTransform X_tree = X_J1_parentbody;
  if (j.parent.body != kNoElement) {
    const BodyIndex pb = body_index_.at(j.parent.body);
    parent_link = model_.body_link[pb];
    X_tree = X_J1_parentbody * model_.body_X_link[pb];
  }
  // A joint driven by a MOTION element has its degrees of freedom as scalar axes that the
  // functions can drive (the table's driven form: a FREE joint's translations).
  const std::vector<JointPrimitive>& prims =
      type.PrimitivesFor(prescribed_joints_.count(j.element) > 0);
  model_.joint_first_link.push_back(model_.nlink());
  model_.joint_nlinks.push_back(static_cast<int>(prims.size()));
  LinkIndex link = parent_link;
  for (size_t k = 0; k < prims.size(); ++k) {
    link = model_.AddLink(link, prims[k].primitive, k == 0 ? X_tree : SpatialTransform{}, ji);
  }

  // The child body: its frame relative to J2 (the last link's frame).
  const ElementIndex b = j.child.body;
  const auto in = Numbers(ix_, b, "INERTIA", 6);
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  if (in) {
    const std::vector<double>& v = *in;
    I << v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2];
  }
  const Eigen::Matrix3d R_in =
      CompileOrientation(ix_, Ref(ix_, b, "ORIENT_INERTIA", kRefOrientation));
  I = R_in * I * R_in.transpose();
  const SpatialTransform X_J2_body = SpatialTransform::FromPose(j.child.R, j.child.p);
  const BodyIndex bi =
      model_.AddBody(std::string(Trim(ix_.at(b).node->Value("NAME"))), link, X_J2_body.Inverse(),
                     Number(ix_, b, "MASS", 0.0), Vec3(ix_, b, "CENTRE_OF_GRAVITY"), I);
  model_.body_loc[bi] = ix_.Loc(b);
  model_.body_path[bi] = ix_.Path(b);
  if (const ElementIndex sys = ix_.at(b).system; sys != kNoElement) {
    model_.body_system[bi] = std::string(Trim(ix_.at(sys).node->Value("NAME")));
  }
  body_index_[b] = bi;
  body_element_.push_back(b);
  model_.joint_child_body.push_back(bi);
}

void Compiler::InitialState() {
  // Positions first: a joint velocity is projected at the joint's initial position, wherever
  // its INITIAL.JOINT_VEL stands in the deck.
  for (const bool velocities : {false, true}) {
    for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
      const std::string& tag = ix_.at(e).node->name;
      const bool is_vel = tag == "INITIAL.JOINT_VEL";
      if (is_vel != velocities) continue;
      if (!is_vel && tag != "INITIAL.JOINT_POS" && tag != "INITIAL.JOINT_STATUS") continue;
      const ElementIndex je = Ref(ix_, e, "JOINT", kRefJoint);
      const auto it = joint_index_.find(je);
      if (it == joint_index_.end()) continue;  // unresolved or not compiled: reported elsewhere
      const JointIndex j = it->second;
      if (tag == "INITIAL.JOINT_STATUS") {
        model_.joint_locked0[j] = Choice(ix_, e, "STATUS") == "LOCK";
      } else if (tag == "INITIAL.JOINT_POS") {
        JointPosition(e, j);
      } else {
        JointVelocity(e, j);
      }
    }
  }
}

void Compiler::SystemVelocities() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    if (ix_.at(e).node->name != "INITIAL.MB_VEL") continue;
    const ElementIndex sys = ix_.at(e).system;
    if (sys == kNoElement) {
      diag_.Error(ix_.Loc(e), "INITIAL.MB_VEL belongs inside the SYSTEM.MODEL it sets moving");
      continue;
    }
    const Eigen::Vector3d V = Vec3(ix_, e, "LIN_VEL"), W = Vec3(ix_, e, "ANG_VEL"),
                          c = Vec3(ix_, e, "CENTRE");
    Vector6d twist;  // [w; v] of the point at the reference-space origin
    twist << W, V - W.cross(c);
    State s = MakeInitialState(model_);
    Kinematics kin;
    int roots = 0;
    bool attached = false;  // hangs from another system (reported above)
    for (const auto& [je, j] : joint_index_) {
      if (ix_.at(je).system != sys) continue;
      const LinkIndex first = model_.joint_first_link[j], last = first + model_.joint_nlinks[j] - 1;
      const LinkIndex parent = model_.link_parent[first];
      if (parent != kWorld) {
        // Inside the system, or hanging from another system's body (which has its own
        // velocity): not a root of this system's motion.
        const BodyIndex pb = ParentBodyOfJoint(model_, j);
        if (pb >= 0 && model_.body_system[pb] != model_.body_system[model_.joint_child_body[j]]) {
          diag_.Error(
              ix_.Loc(e),
              "INITIAL.MB_VEL: joint '" + model_.joint_name[j] +
                  "' hangs the system from another system's body; give its velocity relative "
                  "to that body with INITIAL.JOINT_VEL instead");
          attached = true;
        }
        continue;
      }
      ++roots;
      const int v0 = model_.link_v[first],
                nv = model_.link_v[last] + PrimitiveNv(model_.link_primitive[last]) - v0;
      if (nv == 0) {
        diag_.Warning(ix_.Loc(e), "INITIAL.MB_VEL: joint '" + model_.joint_name[j] +
                                      "' fixes the system to the reference space; it cannot move");
        continue;
      }
      Eigen::MatrixXd J(6, nv);
      for (int k = 0; k < nv; ++k) {
        s.v.setZero();
        s.v[v0 + k] = 1.0;
        ForwardKinematics(model_, s, kin);
        J.col(k) = kin.X_link_world[last].InverseMotion(kin.v_link[last]);
      }
      const Eigen::VectorXd x = J.completeOrthogonalDecomposition().solve(twist);
      if ((J * x - twist).norm() > 1e-9 * (1.0 + twist.norm())) {
        diag_.Warning(ix_.Loc(e),
                      "INITIAL.MB_VEL: joint '" + model_.joint_name[j] +
                          "' cannot give its system the whole velocity; only the part along its "
                          "degrees of freedom is applied");
      }
      model_.v0.segment(v0, nv) += x;
    }
    if (roots == 0 && !attached)
      diag_.Warning(ix_.Loc(e), "INITIAL.MB_VEL: the system has no joint on the reference space");
  }
}

void Compiler::JointPosition(ElementIndex e, JointIndex j) {
  const Node& n = *ix_.at(e).node;
  // Generalised coordinates: their meaning and normalisation are not published (the vendor
  // decks write Q1="1.4142135624" for the reference position of a spherical joint), so
  // they are refused with what the deck can write instead (docs/vendor-decks.md).
  std::string given;
  const Attribute* first = nullptr;
  for (const char* q : {"Q1", "Q2", "Q3", "Q4", "Q5", "Q6", "Q7"}) {
    if (const Attribute* a = n.FindAttribute(q)) {
      given += (given.empty() ? "" : " ") + std::string(q);
      if (!first) first = a;
    }
  }
  if (first) {
    const JointTypeInfo& info = GetJointType(model_.joint_type[j]);
    std::string instead;
    for (std::string_view d : info.dofs) instead += (instead.empty() ? "" : " ") + std::string(d);
    const bool rotation =
        std::any_of(info.primitives.begin(), info.primitives.end(), [](const JointPrimitive& p) {
          return p.primitive == Primitive::kSpherical || p.primitive == Primitive::kFree;
        });
    diag_.Error(ix_.Loc(e, *first),
                "INITIAL.JOINT_POS of " + std::string(info.element) + " '" + model_.joint_name[j] +
                    "': " + given +
                    ": generalised coordinates are not read (their meaning and normalisation "
                    "are not published); give the position as " +
                    instead + (rotation ? " (the rotations also as ORIENT)" : "") +
                    ", or delete them where they hold the reference position "
                    "(docs/vendor-decks.md)");
    return;
  }
  // The joint's degrees of freedom in the table's order, 0 where not given.
  const JointTypeInfo& info = GetJointType(model_.joint_type[j]);
  std::vector<double> x(info.dofs.size());
  for (size_t k = 0; k < x.size(); ++k) x[k] = Number(ix_, e, info.dofs[k], 0);
  const auto value = [&](int dof) { return dof < 0 ? 0.0 : x[dof]; };
  // A three-rotation primitive takes the successive rotation R1..R3 (or ORIENT) as one.
  const std::array<double, 3> r = {Number(ix_, e, "R1", 0), Number(ix_, e, "R2", 0),
                                   Number(ix_, e, "R3", 0)};
  Eigen::Matrix3d R = SuccessiveRotation({0, 1, 2}, r);
  if (n.Has("ORIENT")) R = CompileOrientation(ix_, Ref(ix_, e, "ORIENT", kRefOrientation));
  const Eigen::Quaterniond Q(R);
  // Each primitive coordinate takes the degree of freedom the table gives it.
  for (int k = 0; k < model_.joint_nlinks[j]; ++k) {
    const LinkIndex l = model_.joint_first_link[j] + k;
    const std::array<int, 6>& dof = model_.link_dof[l];
    double* q = model_.q0.data() + model_.link_q[l];
    switch (model_.link_primitive[l]) {
      case Primitive::kFixed:
        break;
      case Primitive::kSpherical:
        q[0] = Q.w(), q[1] = Q.x(), q[2] = Q.y(), q[3] = Q.z();
        break;
      case Primitive::kFree:
        q[0] = value(dof[0]), q[1] = value(dof[1]), q[2] = value(dof[2]);
        q[3] = Q.w(), q[4] = Q.x(), q[5] = Q.y(), q[6] = Q.z();
        break;
      default:  // revolute and prismatic axes
        q[0] = value(dof[0]);
        break;
    }
  }
}

void Compiler::JointVelocity(ElementIndex e, JointIndex j) {
  const JointTypeInfo& info = GetJointType(model_.joint_type[j]);
  const std::string what =
      "INITIAL.JOINT_VEL: " + std::string(info.element) + " '" + model_.joint_name[j] + "'";
  const Eigen::Vector3d vd(Number(ix_, e, "V1", 0), Number(ix_, e, "V2", 0),
                           Number(ix_, e, "V3", 0));  // [m/s] rates of D1..D3
  const Eigen::Vector3d w(Number(ix_, e, "V4", 0), Number(ix_, e, "V5", 0),
                          Number(ix_, e, "V6", 0));  // [rad/s] frame 2 in frame 1, frame-1 axes
  // A translation rate the joint has no D for is dropped, with a warning.
  for (int k = 0; k < 3; ++k) {
    const std::string d = "D" + std::to_string(k + 1);
    if (vd[k] != 0 && std::find(info.dofs.begin(), info.dofs.end(), d) == info.dofs.end()) {
      diag_.Warning(ix_.Loc(e), what + " has no " + d + "; V" + std::to_string(k + 1) + " = " +
                                    FormatRoundTrip(vd[k]) + " m/s is ignored");
    }
  }
  // The angular velocity of frame 2 relative to frame 1 (frame-1 axes) per velocity
  // coordinate of the joint at its initial position: column block R_1k S_k(angular) of
  // link k, R_1k the rotation of link k's frame in frame 1 (the primitives follow each other
  // with no offset inside a joint).
  const LinkIndex first = model_.joint_first_link[j];
  const LinkIndex last = first + model_.joint_nlinks[j] - 1;
  const int v_first = model_.link_v[first];
  const int nv = model_.link_v[last] + PrimitiveNv(model_.link_primitive[last]) - v_first;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, nv);
  std::vector<Eigen::Matrix3d> R_1k(model_.joint_nlinks[j]);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int k = 0; k < model_.joint_nlinks[j]; ++k) {
    const LinkIndex l = first + k;
    const Primitive p = model_.link_primitive[l];
    R = R * PrimitiveTransform(p, model_.q0.data() + model_.link_q[l]).R();
    R_1k[k] = R;
    A.middleCols(model_.link_v[l] - v_first, PrimitiveNv(p)) =
        R * PrimitiveSubspace(p).topRows<3>();
  }
  // Least squares: the part of w the joint's rotations can carry.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nv);
  if (nv > 0) x = A.completeOrthogonalDecomposition().solve(w);
  const double residual = (A * x - w).norm();
  if (residual > 1e-9 * w.norm()) {
    const auto g = [](double v) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", std::abs(v) < 1e-12 ? 0.0 : v);
      return std::string(buf);
    };
    const Eigen::Vector3d applied = A * x;
    diag_.Warning(ix_.Loc(e), what + " cannot carry the angular velocity V4 V5 V6 = (" + g(w[0]) +
                                  " " + g(w[1]) + " " + g(w[2]) +
                                  ") rad/s at its initial position; the part its rotations "
                                  "can carry, (" +
                                  g(applied[0]) + " " + g(applied[1]) + " " + g(applied[2]) +
                                  ") rad/s, is applied (residual " + g(residual) + " rad/s)");
  }
  model_.v0.segment(v_first, nv) = x;
  // Translations: each prismatic axis (and a free primitive's origin) takes the rate of the
  // D the table gives it.
  const auto rate = [&](int dof) { return dof < 0 ? 0.0 : vd[info.dofs[dof][1] - '1']; };
  for (int k = 0; k < model_.joint_nlinks[j]; ++k) {
    const LinkIndex l = first + k;
    const std::array<int, 6>& dof = model_.link_dof[l];
    double* v = model_.v0.data() + model_.link_v[l];
    switch (model_.link_primitive[l]) {
      case Primitive::kPrismaticX:
      case Primitive::kPrismaticY:
      case Primitive::kPrismaticZ:
        v[0] = rate(dof[0]);
        break;
      case Primitive::kFree: {
        // The origin's velocity in link axes from d_dot in the input frame.
        Eigen::Map<Eigen::Vector3d>(v + 3) =
            R_1k[k].transpose() * Eigen::Vector3d(rate(dof[0]), rate(dof[1]), rate(dof[2]));
        break;
      }
      default:
        break;
    }
  }
}

void Compiler::Control() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    const Node& n = *ix_.at(e).node;
    if (n.name == "CONTROL_ANALYSIS.TIME") {
      model_.time_start = Number(ix_, e, "TIME_START");
      model_.time_end = Number(ix_, e, "TIME_END", 0.0);
      model_.time_step = Number(ix_, e, "TIME_STEP", 1e-5);
      const std::string method = Choice(ix_, e, "INT_MTH");
      model_.runge_kutta = method == "RUNGE_KUTTA";
      if (method == "RUNGE_KUTTA_VAR" || method == "CENTRAL_DIF") {
        diag_.Warning(ix_.Loc(e, *n.FindAttribute("INT_MTH")),
                      "INT_MTH=\"" + std::string(method) + "\" is run as fixed-step EULER");
      }
      if (model_.time_end < model_.time_start) {
        diag_.Error(ix_.Loc(e), "TIME_END " + FormatRoundTrip(model_.time_end) +
                                    " is before TIME_START " + FormatRoundTrip(model_.time_start));
      }
    } else if (n.name == "CONTROL_OUTPUT") {
      model_.output_step = Number(ix_, e, "TIME_STEP", 0.0);
      model_.animation_step = Number(ix_, e, "TIME_STEP_ANI", 0.0);
      model_.padding_time = Number(ix_, e, "PADDING_TIME", model_.padding_time);
      model_.filter_ignore = Choice(ix_, e, "FILTER_IGNORE") == "ON";
      extended_all_ = Choice(ix_, e, "EXTENDED_SAMPLING") == "ON";
    }
  }
}

}  // namespace manikin::sim::compile_detail
