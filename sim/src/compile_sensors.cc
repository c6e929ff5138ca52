// Sensors, switches and their logic, joint state changes.

#include "compile_context.h"

namespace manikin::sim::compile_detail {

int Compiler::Component(std::string_view c) {
  return c == "X" ? 0 : c == "Y" ? 1 : c == "Z" ? 2 : c == "XY" ? 4 : 3;
}

void Compiler::Sensors() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    const Node& n = *ix_.at(e).node;
    if (n.name.rfind("SENSOR.", 0) != 0) continue;
    Sensor sn;
    sn.name = std::string(Trim(n.Value("NAME")));
    sn.loc = ix_.Loc(e);
    sn.component = Component(Choice(ix_, e, "COMP"));
    bool ok = true;
    if (n.name == "SENSOR.JOINT_CONSTRAINT") {
      sn.kind = SensorKind::kJointConstraint;
      const auto it = joint_index_.find(Ref(ix_, e, "JOINT", kRefJoint));
      ok = it != joint_index_.end();
      if (ok) sn.joint = it->second;
      sn.torque = Choice(ix_, e, "SIGNAL_TYPE") == "TORQUE";
      sn.child_side = Choice(ix_, e, "SELECT_OBJECT") == "CHILD";
    } else if (n.name == "SENSOR.BODY") {
      sn.kind = SensorKind::kBody;
      static const std::map<std::string_view, BodySignal> kSignals = {
          {"LIN_POS", BodySignal::kLinPos}, {"LIN_DISP", BodySignal::kLinDisp},
          {"LIN_VEL", BodySignal::kLinVel}, {"LIN_ACC", BodySignal::kLinAcc},
          {"ANG_POS", BodySignal::kAngPos}, {"ANG_VEL", BodySignal::kAngVel},
          {"ANG_ACC", BodySignal::kAngAcc}};
      const auto it = kSignals.find(Choice(ix_, e, "SIGNAL_TYPE"));
      if (it != kSignals.end()) sn.body_signal = it->second;
      const auto f = AttachedCrdsys(e, "CRDSYS_OBJECT_1.MB", "");
      ok = f.has_value();
      if (ok) {
        sn.frame1 = *f;
        sn.initial_position_W = InitialPose(sn.frame1).second;
      }
    } else if (n.name == "SENSOR.BODY_REL") {
      sn.kind = SensorKind::kBodyRel;
      const std::string sig = Choice(ix_, e, "SIGNAL_TYPE");
      sn.rel_signal = sig == "DIST_VEL"  ? RelSignal::kDistVel
                      : sig == "REL_POS" ? RelSignal::kRelPos
                      : sig == "REL_VEL" ? RelSignal::kRelVel
                                         : RelSignal::kDist;
      const auto a = AttachedPoint(e, 1), b = AttachedPoint(e, 2);
      ok = a && b;
      if (ok) sn.frame1 = *a, sn.frame2 = *b;
    } else {
      continue;
    }
    if (!ok) {
      diag_.Error(sn.loc,
                  ix_.Describe(e) + " cannot be compiled: what it measures does not resolve");
      continue;
    }
    sensor_index_[e] = static_cast<int>(model_.sensors.size());
    model_.sensors.push_back(std::move(sn));
  }
}

void Compiler::Switches() {
  // Indices first, so that switches may refer to switches defined after them.
  std::vector<ElementIndex> elements;
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    if (ix_.at(e).node->name.rfind("SWITCH.", 0) != 0) continue;
    switch_index_[e] = static_cast<int>(elements.size());
    elements.push_back(e);
  }
  model_.switches.resize(elements.size());
  for (size_t i = 0; i < elements.size(); ++i) {
    const ElementIndex e = elements[i];
    const Node& n = *ix_.at(e).node;
    Switch& sw = model_.switches[i];
    sw.name = std::string(Trim(n.Value("NAME")));
    if (sw.name.empty()) sw.name = "ID " + std::string(Trim(n.Value("ID")));
    sw.loc = ix_.Loc(e);
    if (n.name == "SWITCH.TIME") {
      sw.kind = SwitchKind::kTime;
      sw.time = Number(ix_, e, "TIME", 0.0);
    } else if (n.name == "SWITCH.SENSOR") {
      sw.kind = SwitchKind::kSensor;
      const auto it = sensor_index_.find(Ref(ix_, e, "SENSOR", kRefSensor));
      if (it == sensor_index_.end()) {
        diag_.Error(sw.loc, ix_.Describe(e) + ": its SENSOR is not compiled");
        continue;
      }
      sw.sensor = it->second;
      sw.level = Number(ix_, e, "LEVEL", 0.0);
      sw.delay = Number(ix_, e, "TIME_DELAY");
      sw.greater_equal = Choice(ix_, e, "LOGIC_OPERATOR") != "LE";
    } else if (n.name == "SWITCH.LOGIC") {
      sw.kind = SwitchKind::kLogic;
      CompileLogic(e, sw);
    } else if (n.name == "SWITCH.MULTI_PORT") {
      sw.kind = SwitchKind::kMultiPort;
      std::vector<std::pair<int, SwitchIndex>> ports;
      for (ElementIndex c : ix_.at(e).children) {
        if (ix_.at(c).node->name != "PORT") continue;
        const auto it = switch_index_.find(Ref(ix_, c, "SWITCH", kRefSwitch));
        if (it == switch_index_.end()) {
          diag_.Error(ix_.Loc(c), "PORT: its SWITCH does not resolve");
          continue;
        }
        ports.push_back({static_cast<int>(Number(ix_, c, "SEQ_NR", 1)), it->second});
      }
      std::stable_sort(ports.begin(), ports.end());
      for (const auto& p : ports) sw.ports.push_back(p.second);
    }
  }
}

void Compiler::CompileLogic(ElementIndex e, Switch& sw) {
  const Attribute* a = ix_.at(e).node->FindAttribute("LOGIC_EXPRESSION");
  if (!a) return;
  std::string text = ix_.SubstituteText(e, a->value, nullptr);
  std::string spaced;
  for (char ch : text) {
    if (ch == '(' || ch == ')')
      spaced += std::string(" ") + ch + " ";
    else
      spaced += ch;
  }
  const SourceLoc loc = ix_.Loc(e, *a);
  std::vector<LogicToken::Op> ops;  // operator stack; kSwitch marks '('
  auto precedence = [](LogicToken::Op op) {
    return op == LogicToken::kNot ? 3 : op == LogicToken::kAnd ? 2 : 1;
  };
  bool bad = false;
  for (std::string_view tok : SplitWhitespace(spaced)) {
    if (tok == "(") {
      ops.push_back(LogicToken::kSwitch);
    } else if (tok == ")") {
      while (!ops.empty() && ops.back() != LogicToken::kSwitch)
        sw.logic.push_back({ops.back(), -1}), ops.pop_back();
      if (ops.empty())
        bad = true;
      else
        ops.pop_back();
    } else if (tok == "AND" || tok == "OR" || tok == "NOT") {
      const LogicToken::Op op = tok == "AND"  ? LogicToken::kAnd
                                : tok == "OR" ? LogicToken::kOr
                                              : LogicToken::kNot;
      // NOT is a prefix operator (right-associative); AND and OR are left-associative.
      while (op != LogicToken::kNot && !ops.empty() && ops.back() != LogicToken::kSwitch &&
             precedence(ops.back()) >= precedence(op)) {
        sw.logic.push_back({ops.back(), -1});
        ops.pop_back();
      }
      ops.push_back(op);
    } else {
      const auto it = switch_index_.find(ix_.Resolve(e, tok, kRefSwitch).element);
      if (it == switch_index_.end()) {
        diag_.Error(loc, "LOGIC_EXPRESSION: '" + std::string(tok) + "' is not a switch");
        return;
      }
      sw.logic.push_back({LogicToken::kSwitch, it->second});
    }
  }
  while (!ops.empty()) {
    if (ops.back() == LogicToken::kSwitch) bad = true;
    sw.logic.push_back({ops.back(), -1});
    ops.pop_back();
  }
  // The expression must reduce to exactly one value.
  int depth = 0;
  for (const LogicToken& t : sw.logic) {
    if (t.op == LogicToken::kSwitch)
      ++depth;
    else if (t.op != LogicToken::kNot)
      --depth;
    if (depth < 1) bad = true;
  }
  if (bad || depth != 1)
    diag_.Error(loc, "LOGIC_EXPRESSION \"" + text + "\" is not a well-formed expression");
}

void Compiler::JointStateChanges() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    const Node& n = *ix_.at(e).node;
    if (n.name != "STATE.JOINT") continue;
    JointStateChange c;
    c.loc = ix_.Loc(e);
    const auto sw = switch_index_.find(Ref(ix_, e, "SWITCH", kRefSwitch));
    if (sw == switch_index_.end()) {
      diag_.Error(c.loc, ix_.Describe(e) + ": its SWITCH does not resolve");
      continue;
    }
    c.sw = sw->second;
    const std::string list = ix_.SubstituteText(e, n.Value("JOINT_LIST"), nullptr);
    for (std::string_view item : SplitWhitespace(list)) {
      const auto it = joint_index_.find(ix_.Resolve(e, item, kRefJoint).element);
      if (it != joint_index_.end()) c.joints.push_back(it->second);
    }
    if (n.Has("STIF_ROT")) c.stiffness_scale_rotational = Number(ix_, e, "STIF_ROT", 1.0);
    if (n.Has("STIF_TRA")) c.stiffness_scale_translational = Number(ix_, e, "STIF_TRA", 1.0);
    model_.joint_state_changes.push_back(std::move(c));
  }
}

}  // namespace manikin::sim::compile_detail
