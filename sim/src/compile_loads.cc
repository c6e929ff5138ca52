// Loads: prescribed motions, acceleration fields, characteristics and restraints.

#include "compile_context.h"

namespace manikin::sim::compile_detail {

std::optional<PiecewiseLinear> Compiler::UsedFunction(ElementIndex user, ElementIndex function) {
  std::optional<PiecewiseLinear> f = FunctionFromDeck(ix_, function, diag_);
  if (!f) return std::nullopt;
  auto scale_of = [&](ElementIndex e) {
    FunctionScale s;
    s.x_scale = Number(ix_, e, "X_SCALE");
    s.y_scale = Number(ix_, e, "Y_SCALE");
    // FUNC_MOD scales only; FUNC_USAGE.2D also offsets.
    const bool offsets = ix_.at(e).node->name == "FUNC_USAGE.2D";
    s.x_offset = offsets ? Number(ix_, e, "X_OFFSET") : 0.0;
    s.y_offset = offsets ? Number(ix_, e, "Y_OFFSET") : 0.0;
    return s;
  };
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    if (ix_.at(e).node->name == "FUNC_MOD" && Ref(ix_, e, "FUNC", kRefFunction) == function) {
      f = f->Scaled(scale_of(e));
    }
  }
  for (ElementIndex c : ix_.at(user).children) {
    if (ix_.at(c).node->name == "FUNC_USAGE.2D" && Ref(ix_, c, "FUNC", kRefFunction) == function) {
      f = f->Scaled(scale_of(c));
    }
  }
  return f;
}

void Compiler::Fields() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    if (ix_.at(e).node->name != "LOAD.SYSTEM_ACC") continue;
    AccelerationField field;
    const char* names[3] = {"AX_FUNC", "AY_FUNC", "AZ_FUNC"};
    for (int k = 0; k < 3; ++k) {
      const ElementIndex fe = Ref(ix_, e, names[k], kRefFunction);
      if (fe == kNoElement) continue;
      std::optional<PiecewiseLinear> f = UsedFunction(e, fe);
      if (!f) continue;
      // A table whose ordinates are all equal is a constant acceleration.
      const std::vector<double>& y = f->y();
      if (std::all_of(y.begin(), y.end(), [&](double v) { return v == y[0]; })) {
        field.constant[k] = f->Evaluate(0.0);
      } else {
        field.function[k] = std::move(f);
      }
    }
    // The systems it acts on.
    std::vector<ElementIndex> systems;
    bool all = false;
    const std::string list = ix_.SubstituteText(e, ix_.at(e).node->Value("SYSTEM_LIST"), nullptr);
    for (std::string_view item : SplitWhitespace(list)) {
      if (item == "ALL") {
        all = true;
      } else if (const ElementIndex s = ix_.Resolve(e, item, kRefSystem).element; s != kNoElement) {
        systems.push_back(s);
      }
    }
    field.on_link.assign(model_.nlink(), false);
    for (LinkIndex l = 0; l < model_.nlink(); ++l) {
      const BodyIndex b = model_.link_body[l];
      if (b < 0) continue;
      const ElementIndex sys = ix_.at(body_element_[b]).system;
      field.on_link[l] = all || std::find(systems.begin(), systems.end(), sys) != systems.end();
    }
    model_.fields.push_back(std::move(field));
  }
}

void Compiler::Motions() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    const Node& n = *ix_.at(e).node;
    if (n.name.rfind("MOTION.JOINT_", 0) != 0) continue;
    const int kind = n.name == "MOTION.JOINT_POS" ? 0 : n.name == "MOTION.JOINT_VEL" ? 1 : 2;
    const auto jt = joint_index_.find(Ref(ix_, e, "JOINT", kRefJoint));
    if (jt == joint_index_.end()) {
      diag_.Error(ix_.Loc(e), ix_.Describe(e) + ": its JOINT is not part of the simulated tree");
      continue;
    }
    const JointIndex j = jt->second;
    // The link of each degree of freedom of the joint.
    std::map<std::string, LinkIndex> link_of;
    int rot = 0;
    for (int k = 0; k < model_.joint_nlinks[j]; ++k) {
      const LinkIndex l = model_.joint_first_link[j] + k;
      switch (model_.link_primitive[l]) {
        case Primitive::kRevoluteX:
        case Primitive::kRevoluteY:
        case Primitive::kRevoluteZ:
          link_of["R" + std::to_string(++rot)] = l;
          break;
        case Primitive::kPrismaticX:
          link_of["D1"] = l;
          break;
        case Primitive::kPrismaticY:
          link_of["D2"] = l;
          break;
        case Primitive::kPrismaticZ:
          link_of["D3"] = l;
          break;
        default:
          break;
      }
    }
    for (const char* dof : {"D1", "D2", "D3", "R1", "R2", "R3"}) {
      const std::string attr = std::string(dof) + "_FUNC";
      const ElementIndex f = Ref(ix_, e, attr, kRefFunction);
      if (f == kNoElement) continue;
      const SourceLoc loc = ix_.Loc(e, *n.FindAttribute(attr));
      const auto it = link_of.find(dof);
      if (it == link_of.end()) {
        diag_.Error(
            loc,
            attr + ": " + std::string(JointTypeName(model_.joint_type[j])) + " '" +
                model_.joint_name[j] + "' has no scalar " + dof +
                " to prescribe (rotations of spherical and free joints cannot be prescribed; use "
                "revolute or universal joints)");
        continue;
      }
      std::optional<PiecewiseLinear> fn = UsedFunction(e, f);
      if (!fn) continue;
      const LinkIndex l = it->second;
      if (model_.link_prescribed[l] >= 0) {
        diag_.Error(loc, attr + ": " + std::string(dof) + " of '" + model_.joint_name[j] +
                             "' is already prescribed");
        continue;
      }
      model_.link_prescribed[l] = static_cast<int>(model_.prescribed.size());
      model_.prescribed.push_back({loc, l, kind, std::move(*fn)});
      const PrescribedMotion& pm = model_.prescribed.back();
      const double t0 = model_.time_start;
      if (kind == 0) {
        model_.q0[model_.link_q[l]] = pm.function.Evaluate(t0);
        model_.v0[model_.link_v[l]] = pm.function.Slope(t0);
      } else if (kind == 1) {
        model_.v0[model_.link_v[l]] = pm.function.Evaluate(t0);
      }
    }
  }
}

std::optional<AttachedFrame> Compiler::Attach(ElementIndex user, const Frame& f) {
  AttachedFrame a;
  if (f.body == kNoElement) {
    a.R_LF = f.R;
    a.p_LoFo_L = f.p;
    return a;
  }
  const auto it = body_index_.find(f.body);
  if (it == body_index_.end()) {
    diag_.Error(ix_.Loc(user), ix_.Describe(user) + ": " + ix_.Describe(f.body) +
                                   " is not part of the simulated tree");
    return std::nullopt;
  }
  a.body = it->second;
  a.link = model_.body_link[a.body];
  const SpatialTransform& X = model_.body_X_link[a.body];  // link -> body
  a.R_LF = X.R() * f.R;
  a.p_LoFo_L = X.r + X.R() * f.p;
  return a;
}

std::optional<AttachedFrame> Compiler::AttachedCrdsys(ElementIndex owner, std::string_view mb,
                                                      std::string_view ref) {
  const auto f = FrameOf(owner, mb, ref);
  if (!f) return std::nullopt;
  return Attach(owner, *f);
}

std::optional<AttachedFrame> Compiler::AttachedPoint(ElementIndex owner, int n) {
  const std::string mb = "POINT_OBJECT_" + std::to_string(n) + ".MB";
  const std::string ref = "POINT_OBJECT_" + std::to_string(n) + ".REF";
  Frame f;
  if (const ElementIndex c = ix_.FindChild(owner, mb); c != kNoElement) {
    f.body = Ref(ix_, c, "BODY", kRefBody);
    if (f.body == kNoElement) return std::nullopt;
    f.p = Vec3(ix_, c, "POS");
  } else if (const ElementIndex c = ix_.FindChild(owner, ref); c != kNoElement) {
    const ElementIndex pt = Ref(ix_, c, "POINT_REF", kRefPoint);
    if (pt == kNoElement) {
      f.p = Vec3(ix_, c, "POS");
    } else if (ix_.at(pt).node->name == "POINT_OBJECT.MB") {
      f.body = Ref(ix_, pt, "BODY", kRefBody);
      if (f.body == kNoElement) return std::nullopt;
      f.p = Vec3(ix_, pt, "POS");
      if (Choice(ix_, pt, "CRDSYS") == "CG") f.p += Vec3(ix_, f.body, "CENTRE_OF_GRAVITY");
    } else {
      f.p = Vec3(ix_, pt, "POS");
    }
  } else {
    return std::nullopt;
  }
  return Attach(owner, f);
}

std::optional<LoadCharacteristic> Compiler::Characteristic(ElementIndex user, ElementIndex c) {
  if (c == kNoElement) return std::nullopt;
  const Node& n = *ix_.at(c).node;
  if (n.name == "CHARACTERISTIC.ENCRYPTED") {
    diag_.Error(ix_.Loc(c), ix_.Describe(c) + " used by " + ix_.Describe(user) +
                                " is encrypted and cannot be simulated; supply an open "
                                "CHARACTERISTIC.LOAD with its tables");
    return std::nullopt;
  }
  LoadCharacteristic ch;
  auto function = [&](std::string_view attr) -> std::optional<PiecewiseLinear> {
    const ElementIndex f = Ref(ix_, c, attr, kRefFunction);
    return f == kNoElement ? std::nullopt : UsedFunction(c, f);
  };
  ch.load_function = function("LOAD_FUNC");
  ch.unload_function = function("UNLOAD_FUNC");
  ch.damping_velocity_function = function("DAMP_VEL_FUNC");
  ch.damping_amplification_function = function("DAMP_AMP_FUNC");
  const std::string hys = Choice(ix_, c, "HYS_MODEL");
  ch.hysteresis_model = hys == "1"   ? HysteresisModel::kModel1
                        : hys == "2" ? HysteresisModel::kModel2
                                     : HysteresisModel::kNone;
  ch.hysteresis_slope = Number(ix_, c, "HYS_SLOPE", 0.0);
  ch.elastic_limit = Number(ix_, c, "ELAS_LIMIT", 0.0);
  ch.damping_coefficient = Number(ix_, c, "DAMP_COEF");
  if (n.Has("UNLOAD_FUNC") && ch.hysteresis_model == HysteresisModel::kNone &&
      warned_unload_.insert(c).second) {
    diag_.Warning(ix_.Loc(c, *n.FindAttribute("UNLOAD_FUNC")),
                  ix_.Describe(c) +
                      ": UNLOAD_FUNC is not used with HYS_MODEL=\"NONE\" (set HYS_MODEL "
                      "1 or 2 to unload along it)");
  }
  try {
    ValidateCharacteristic(ch);
  } catch (const std::exception& ex) {
    diag_.Error(ix_.Loc(c), ix_.Describe(c) + ": " + ex.what());
    return std::nullopt;
  }
  return ch;
}

void Compiler::AddComponent(Restraint& r, ElementIndex user, ElementIndex ch_element, int dof,
                            int load, double friction, double extra_damping) {
  std::optional<LoadCharacteristic> ch = Characteristic(user, ch_element);
  if (!ch) return;
  ch->friction_load = friction;
  ch->damping_coefficient += extra_damping;
  const std::string name = RestraintDofName(r, dof);
  const bool rotational = name[0] == 'R' || name == "bending" || name == "torsion";
  // Into the model's pools: the characteristic, and the component after the restraint's
  // others (a restraint's components are added in one go, so they are contiguous).
  if (r.ncomponents == 0) r.first_component = static_cast<int>(model_.restraint_components.size());
  model_.restraint_components.push_back({dof, load, static_cast<int>(model_.characteristics.size()),
                                         model_.nhysteresis++, rotational});
  model_.characteristics.push_back(std::move(*ch));
  ++r.ncomponents;
}

void Compiler::Restraints() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    const Node& n = *ix_.at(e).node;
    if (n.name.rfind("RESTRAINT.", 0) != 0) continue;
    Restraint r;
    const SourceLoc loc = ix_.Loc(e);
    bool ok = true;
    auto need = [&](std::optional<AttachedFrame> f, AttachedFrame& into) {
      if (f)
        into = *f;
      else
        ok = false;
    };
    auto joint = [&]() -> JointIndex {
      const auto it = joint_index_.find(Ref(ix_, e, "JOINT", kRefJoint));
      if (it == joint_index_.end()) {
        diag_.Error(loc, ix_.Describe(e) + ": its JOINT is not part of the simulated tree");
        ok = false;
        return -1;
      }
      return it->second;
    };
    if (n.name == "RESTRAINT.CARDAN") {
      r.kind = RestraintKind::kCardan;
      need(AttachedCrdsys(e, "CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_1.REF"), r.frame1);
      need(AttachedCrdsys(e, "CRDSYS_OBJECT_2.MB", ""), r.frame2);
      for (int k = 0; k < 3; ++k) {
        const std::string q = "R" + std::to_string(k + 1);
        const ElementIndex c = Ref(ix_, e, q + "_CHAR", kRefCharLoad | kRefCharContact);
        if (c != kNoElement) AddComponent(r, e, c, k, k, Number(ix_, e, q + "_FRIC_TORQUE", 0.0));
      }
      if (const auto ramp = Numbers(ix_, e, "RAMP", 2))
        r.ramp_start = (*ramp)[0], r.ramp_end = (*ramp)[1];
    } else if (n.name == "RESTRAINT.JOINT") {
      r.kind = RestraintKind::kJoint;
      r.joint = joint();
      if (!ok) continue;
      const size_t ndof = JointDofNames(model_.joint_type[r.joint]).size();
      for (size_t k = 0; k < 6; ++k) {
        const std::string q = "Q" + std::to_string(k + 1);
        const ElementIndex c = Ref(ix_, e, q + "_CHAR", kRefCharLoad);
        if (c == kNoElement) continue;
        if (k >= ndof) {
          diag_.Error(ix_.Loc(e, *n.FindAttribute(q + "_CHAR")),
                      q + "_CHAR: " + std::string(JointTypeName(model_.joint_type[r.joint])) +
                          " '" + model_.joint_name[r.joint] + "' has " + std::to_string(ndof) +
                          " degrees of freedom");
          continue;
        }
        AddComponent(r, e, c, static_cast<int>(k), static_cast<int>(k),
                     Number(ix_, e, q + "_FRIC_LOAD", 0.0));
      }
    } else if (n.name == "RESTRAINT.SIX_DOF") {
      r.kind = RestraintKind::kSixDof;
      r.joint = joint();
      if (!ok) continue;
      r.frame1 = JointFrame(r.joint, false);
      r.frame2 = JointFrame(r.joint, true);
      const Primitive p = model_.link_primitive[model_.joint_first_link[r.joint]];
      r.on_ball_joint = model_.joint_nlinks[r.joint] == 1 &&
                        (p == Primitive::kSpherical || p == Primitive::kFree);
      for (ElementIndex c : ix_.at(e).children) {
        const Node& cn = *ix_.at(c).node;
        if (cn.name != "COMP_SIX_DOF") continue;
        AddComponent(r, c, Ref(ix_, c, "CHAR", kRefCharLoad), DofIndex(Choice(ix_, c, "DOF_TYPE")),
                     DofIndex(Choice(ix_, c, "LOAD_TYPE")), Number(ix_, c, "FRIC_LOAD", 0.0));
      }
    } else if (n.name == "RESTRAINT.POINT") {
      r.kind = RestraintKind::kPoint;
      need(AttachedCrdsys(e, "CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_1.REF"), r.frame1);
      need(AttachedPoint(e, 2), r.frame2);
      for (int k = 0; k < 3; ++k) {
        const ElementIndex c = Ref(ix_, e, "D" + std::to_string(k + 1) + "_CHAR", kRefCharLoad);
        if (c != kNoElement) AddComponent(r, e, c, k, k);
      }
      if (ok && Choice(ix_, e, "COINCIDE_POINT") != "NONE" && !n.Value("COINCIDE_POINT").empty()) {
        Coincide(r, Choice(ix_, e, "COINCIDE_POINT") == "2_WITH_1");
      }
    } else if (n.name == "RESTRAINT.FLEX_TORS") {
      r.kind = RestraintKind::kFlexTors;
      need(AttachedCrdsys(e, "CRDSYS_OBJECT_1.MB", ""), r.frame1);
      need(AttachedCrdsys(e, "CRDSYS_OBJECT_2.MB", ""), r.frame2);
      const double damp = Number(ix_, e, "DAMP_COEF", 0.0),
                   fric = Number(ix_, e, "FRIC_TORQUE", 0.0);
      if (const ElementIndex c = Ref(ix_, e, "BENDING_CHAR", kRefCharLoad); c != kNoElement)
        AddComponent(r, e, c, 0, 0, fric, damp);
      if (const ElementIndex c = Ref(ix_, e, "TORSION_CHAR", kRefCharLoad); c != kNoElement)
        AddComponent(r, e, c, 1, 1, fric, damp);
      if (const ElementIndex f = Ref(ix_, e, "BENDING_TORQUE_FUNC", kRefFunction); f != kNoElement)
        r.bending_direction_scale = UsedFunction(e, f);
    } else if (n.name == "RESTRAINT.KELVIN") {
      r.kind = RestraintKind::kKelvin;
      need(AttachedPoint(e, 1), r.frame1);
      need(AttachedPoint(e, 2), r.frame2);
      AddComponent(r, e, Ref(ix_, e, "CHAR", kRefCharLoad), 0, 0);
      if (ok) {
        r.undeformed_length =
            n.Has("UND_LENGTH")
                ? Number(ix_, e, "UND_LENGTH", 0.0)
                : (InitialPose(r.frame2).second - InitialPose(r.frame1).second).norm();
      }
    } else {
      continue;
    }
    if (!ok) {
      diag_.Error(loc, ix_.Describe(e) +
                           " cannot be compiled: its coordinate systems or points do not "
                           "resolve (see manikin-check)");
      continue;
    }
    model_.restraints.push_back(std::move(r));
    model_.restraint_name.emplace_back(Trim(n.Value("NAME")));
    model_.restraint_path.push_back(ix_.Path(e));
    model_.restraint_loc.push_back(loc);
    restraint_index_[e] = static_cast<int>(model_.restraints.size()) - 1;
  }
}

int Compiler::DofIndex(std::string_view dof) {
  static const char* kNames[6] = {"D1", "D2", "D3", "R1", "R2", "R3"};
  for (int k = 0; k < 6; ++k) {
    if (dof == kNames[k]) return k;
  }
  return 0;
}

AttachedFrame Compiler::JointFrame(JointIndex j, bool child) {
  AttachedFrame a;
  const LinkIndex first = model_.joint_first_link[j];
  if (child) {
    a.link = first + model_.joint_nlinks[j] - 1;
    a.body = model_.joint_child_body[j];
    return a;
  }
  // Frame 1 is the input frame of the first primitive: X_tree from the parent link.
  a.link = model_.link_parent[first];
  a.body = a.link == kWorld ? -1 : model_.link_body[a.link];
  const SpatialTransform& X = model_.link_X_tree[first];  // parent link -> J1
  a.R_LF = X.R();
  a.p_LoFo_L = X.r;
  return a;
}

std::pair<Eigen::Matrix3d, Eigen::Vector3d> Compiler::InitialPose(const AttachedFrame& f) {
  if (!initial_kin_) {
    initial_kin_.emplace();
    const State s = MakeInitialState(model_);
    ForwardKinematics(model_, s, *initial_kin_);
  }
  if (f.link == kWorld) return {f.R_LF, f.p_LoFo_L};
  const SpatialTransform& X = initial_kin_->X_link_world[f.link];
  return {X.R() * f.R_LF, X.r + X.R() * f.p_LoFo_L};
}

void Compiler::Coincide(Restraint& r, bool two_with_one) {
  AttachedFrame& moved = two_with_one ? r.frame2 : r.frame1;
  const Eigen::Vector3d target = InitialPose(two_with_one ? r.frame1 : r.frame2).second;
  if (moved.link == kWorld) {
    moved.p_LoFo_L = target;
    return;
  }
  const SpatialTransform& X = initial_kin_->X_link_world[moved.link];
  moved.p_LoFo_L = X.E * (target - X.r);
}

}  // namespace manikin::sim::compile_detail
