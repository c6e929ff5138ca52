#include "manikin/sim/compile.h"

// Compiling a deck into a Model: the order of the passes, the orientation elements and the entry
// points.

#include "compile_context.h"

namespace manikin::sim {

namespace compile_detail {

std::optional<Model> Compiler::Run() {
  const int errors_before = diag_.error_count();
  // Joints with prescribed motion (a FREE one is built from scalar translations then).
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    if (ix_.at(e).node->name.rfind("MOTION.JOINT_", 0) == 0)
      prescribed_joints_.insert(Ref(ix_, e, "JOINT", kRefJoint));
  }
  CollectJoints();
  BuildTree();
  BuildJointDofLayout(model_);  // the joint table's layout, read by the passes below
  Control();
  InitialState();
  SystemVelocities();
  Motions();
  Fields();
  Restraints();
  Sensors();
  Switches();
  JointStateChanges();
  Surfaces();
  SurfaceGroups();
  FeModels();
  Contacts();
  Outputs();
  if (diag_.error_count() > errors_before) return std::nullopt;
  return std::move(model_);
}

}  // namespace compile_detail

using compile_detail::AxisOf;
using compile_detail::Choice;
using compile_detail::Number;
using compile_detail::Numbers;
using compile_detail::Vec3;

Eigen::Matrix3d CompileOrientation(const DeckIndex& ix, ElementIndex o) {
  if (o == kNoElement) return Eigen::Matrix3d::Identity();
  const Node& n = *ix.at(o).node;
  if (n.name == "ORIENTATION.SUCCESSIVE_ROT") {
    const std::array<Axis, 3> axes = {AxisOf(Choice(ix, o, "AXIS_1"), 0),
                                      AxisOf(Choice(ix, o, "AXIS_2"), 1),
                                      AxisOf(Choice(ix, o, "AXIS_3"), 2)};
    return SuccessiveRotation(axes,
                              {Number(ix, o, "R1"), Number(ix, o, "R2"), Number(ix, o, "R3")});
  }
  if (n.name == "ORIENTATION.MATRIX") {
    const auto m = Numbers(ix, o, "MATRIX", 9);
    if (!m) return Eigen::Matrix3d::Identity();
    Eigen::Matrix3d R;
    R << (*m)[0], (*m)[1], (*m)[2], (*m)[3], (*m)[4], (*m)[5], (*m)[6], (*m)[7], (*m)[8];
    // Re-orthonormalise the few-digit matrices decks carry (the checker allows 1e-3).
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return svd.matrixU() * svd.matrixV().transpose();
  }
  if (n.name == "ORIENTATION.VECTOR") {
    const Eigen::Vector3d x = Vec3(ix, o, "VECTOR_1").normalized();
    const Eigen::Vector3d y = Vec3(ix, o, "VECTOR_2").cross(x).normalized();
    Eigen::Matrix3d R;
    R.col(0) = x;
    R.col(1) = y;
    R.col(2) = x.cross(y);
    return R;
  }
  return Eigen::Matrix3d::Identity();
}

std::optional<Model> CompileDeck(const DeckIndex& index, Diagnostics& diag) {
  return compile_detail::Compiler(index, diag).Run();
}

std::optional<Model> CompileDeckFile(const std::string& path, const ReadOptions& options,
                                     Diagnostics& diag) {
  const Deck deck = ReadDeck(path, options, diag);
  CheckDeck(deck, diag);
  std::optional<Model> model;
  if (!diag.HasErrors()) {
    const DeckIndex index(deck, diag);
    if (!diag.HasErrors()) model = CompileDeck(index, diag);
    if (model) CheckStability(*model, diag);
  }
  diag.SortAndUnique();
  if (diag.HasErrors()) return std::nullopt;
  return model;
}

}  // namespace manikin::sim
