// Outputs: time-history channels, their filters and the injury criteria's inputs.

#include "compile_context.h"

namespace manikin::sim::compile_detail {

void Compiler::Outputs() {
  model_.run_name = ix_.deck().documents.empty() ? "run" : Stem(ix_.deck().documents[0].path);
  std::map<std::pair<std::string, std::string>, int> file_of;  // (base, family) -> index
  auto file = [&](const std::string& base, const std::string& family) -> OutputFileSpec& {
    const auto key = std::make_pair(base, family);
    auto it = file_of.find(key);
    if (it == file_of.end()) {
      it = file_of.emplace(key, static_cast<int>(model_.output_files.size())).first;
      model_.output_files.push_back({base, family, {}});
    }
    return model_.output_files[it->second];
  };
  for (ElementIndex th = 0; th < static_cast<ElementIndex>(ix_.elements().size()); ++th) {
    const Node& n = *ix_.at(th).node;
    if (n.name != "TIME_HISTORY_MB" && n.name != "TIME_HISTORY_CONTACT") continue;
    std::string base = Choice(ix_, th, "FILENAME");
    if (base.empty()) base = model_.run_name;
    const std::string format = Choice(ix_, th, "WRITE_FORMAT");
    if (!format.empty() && format != "CSV") {
      diag_.Warning(
          ix_.Loc(th, *n.FindAttribute("WRITE_FORMAT")),
          "WRITE_FORMAT=\"" + std::string(format) + "\": time histories are written as CSV");
    }
    static const std::pair<const char*, const char*> kLists[] = {
        {"BODY_OUTPUT_LIST", "OUTPUT_BODY"},
        {"BODY_REL_OUTPUT_LIST", "OUTPUT_BODY_REL"},
        {"JOINT_CONSTRAINT_OUTPUT_LIST", "OUTPUT_JOINT_CONSTRAINT"},
        {"JOINT_DOF_OUTPUT_LIST", "OUTPUT_JOINT_DOF"},
        {"RESTRAINT_OUTPUT_LIST", "OUTPUT_RESTRAINT"},
        {"SENSOR_OUTPUT_LIST", "OUTPUT_SENSOR"},
        {"SWITCH_OUTPUT_LIST", "OUTPUT_SWITCH"},
        {"CONTACT_OUTPUT_LIST", "OUTPUT_CONTACT"}};
    for (const auto& [list, tag] : kLists) {
      const Attribute* a = n.FindAttribute(list);
      if (!a) continue;
      const std::string text = ix_.SubstituteText(th, a->value, nullptr);
      std::vector<ElementIndex> outputs;
      for (std::string_view item : SplitWhitespace(text)) {
        if (item == "ALL") {
          for (ElementIndex o = 0; o < static_cast<ElementIndex>(ix_.elements().size()); ++o) {
            if (ix_.at(o).node->name == tag) outputs.push_back(o);
          }
        } else if (const ElementIndex o = ix_.Resolve(th, item, ~0u).element; o != kNoElement) {
          outputs.push_back(o);
        }
      }
      for (ElementIndex o : outputs) {
        for (auto& [family, channel] : OutputChannels(o))
          file(base, family).channels.push_back(std::move(channel));
      }
    }
  }
  // One rule for every family: a column's signal is the NAME of the element it is about,
  // its path where two elements of the file share the NAME.
  for (OutputFileSpec& f : model_.output_files) {
    std::map<std::string, std::set<std::string>> paths_of;
    for (const Channel& c : f.channels) paths_of[c.column.signal].insert(c.element_path);
    for (Channel& c : f.channels) {
      if (paths_of[c.column.signal].size() > 1) c.column.signal = c.element_path;
    }
  }
  Injuries();
}

namespace {

// The criterion of each INJURY.* element.
const std::map<std::string_view, InjuryKind> kInjuryKinds = {
    {"INJURY.HIC", InjuryKind::kHic},
    {"INJURY.CONTIGUOUS_3MS", InjuryKind::kContiguous3ms},
    {"INJURY.CUMULATIVE_3MS", InjuryKind::kCumulative3ms},
    {"INJURY.VC", InjuryKind::kVc},
    {"INJURY.LOAD_CELL", InjuryKind::kLoadCell},
    {"INJURY.NIJ", InjuryKind::kNij},
    {"INJURY.NKM", InjuryKind::kNkm},
    {"INJURY.NIC", InjuryKind::kNic},
    {"INJURY.FNIC", InjuryKind::kFnic},
    {"INJURY.CTI", InjuryKind::kCti},
    {"INJURY.FFC", InjuryKind::kFfc}};

}  // namespace

void Compiler::Injuries() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    const Node& n = *ix_.at(e).node;
    const auto kind = kInjuryKinds.find(n.name);
    if (kind == kInjuryKinds.end()) continue;
    Injury inj;
    inj.name = std::string(Trim(n.Value("NAME")));
    inj.element = n.name;
    inj.loc = ix_.Loc(e);
    inj.kind = kind->second;
    bool ok = true;
    // Load-cell inputs read the side SELECT_OBJECT names (CHILD for LOAD_CELL, else PARENT).
    const std::string side = Choice(ix_, e, "SELECT_OBJECT");
    const int child = side.empty()      ? (inj.kind == InjuryKind::kLoadCell ? 1 : 0)
                      : side == "CHILD" ? 1
                                        : 0;
    // One input: the channels of the output `attr` names, checked for its signal type;
    // criteria reading the same output (and side) share its channels.
    auto input = [&](std::string_view attr, std::string_view want_signal, bool distance) {
      const ElementIndex o = Ref(ix_, e, attr, ~0u);
      if (o == kNoElement) {
        ok = false;  // the checker has said why
        return;
      }
      if (!want_signal.empty() && Choice(ix_, o, "SIGNAL_TYPE") != want_signal) {
        diag_.Error(ix_.Loc(e, *n.FindAttribute(attr)),
                    inj.element + " " + inj.name + ": " + std::string(attr) + " names " +
                        ix_.Describe(o) + " whose SIGNAL_TYPE is \"" +
                        Choice(ix_, o, "SIGNAL_TYPE") + "\"; it needs " + std::string(want_signal));
        ok = false;
        return;
      }
      const auto key = std::make_tuple(o, distance, child);
      auto shared = injury_inputs_.find(key);
      if (shared == injury_inputs_.end()) {
        std::vector<Channel> channels;
        if (distance) {
          channels = DistanceChannel(o);
        } else {
          for (auto& fc : OutputChannels(o)) channels.push_back(std::move(fc.second));
          for (const Channel& c : channels) {
            if (c.source == ChannelSource::kProbe) model_.probes[c.index].child_side = child == 1;
          }
        }
        shared = injury_inputs_.emplace(key, std::move(channels)).first;
      }
      const std::vector<Channel>& channels = shared->second;
      if (channels.empty()) {
        ok = false;
        return;
      }
      inj.inputs.push_back(channels);
      inj.input_names.push_back(std::string(Trim(ix_.at(o).node->Value("NAME"))));
    };
    try {
      switch (inj.kind) {
        case InjuryKind::kHic:
          input("OUTPUT_ACC", "LIN_ACC", false);
          inj.window = Number(ix_, e, "TIME_WINDOW");
          break;
        case InjuryKind::kContiguous3ms:
        case InjuryKind::kCumulative3ms:
          input("OUTPUT_ACC", "LIN_ACC", false);
          break;
        case InjuryKind::kVc:
          input("OUTPUT_DISP", "", true);
          inj.chest_depth = Number(ix_, e, "CHEST_DEPTH", 0.0);
          inj.scale = Number(ix_, e, "SCALE_FACTOR");
          inj.deform_const = Number(ix_, e, "DEFORM_CONST");
          break;
        case InjuryKind::kLoadCell: {
          input("OUTPUT_LOAD", "", false);
          inj.component = AxisOf(Choice(ix_, e, "COMP"), 3);  // R: 3
          break;
        }
        case InjuryKind::kNij:
        case InjuryKind::kNkm:
        case InjuryKind::kFnic:
          input("OUTPUT_FORCE", "FORCE", false);
          input("OUTPUT_TORQUE", "TORQUE", false);
          inj.option = Choice(ix_, e, inj.kind == InjuryKind::kFnic ? "COMPONENT" : "LOAD_CASE");
          inj.condyle_offset = Number(ix_, e, "CONDYLE_OFFSET");
          inj.table_key =
              Choice(ix_, e, inj.kind == InjuryKind::kFnic ? "LIMIT_CURVE" : "INTERCEPTS");
          break;
        case InjuryKind::kFfc:
          input("OUTPUT_FORCE", "FORCE", false);
          inj.table_key = Choice(ix_, e, "LIMIT_CURVE");
          break;
        case InjuryKind::kNic:
          input("OUTPUT_ACC_T1", "LIN_ACC", false);
          input("OUTPUT_ACC_HEAD", "LIN_ACC", false);
          inj.time_end = Number(ix_, e, "TIME_END", 0.0);
          inj.length = Number(ix_, e, "LENGTH");
          break;
        case InjuryKind::kCti:
          input("OUTPUT_ACC", "LIN_ACC", false);
          input("OUTPUT_DISP", "", true);
          inj.table_key = Choice(ix_, e, "INTERCEPTS");
          break;
      }
      ResolveTableKey(inj);
    } catch (const std::invalid_argument& x) {
      // An intercept table or limit curve that does not exist.
      const char* attr = inj.kind == InjuryKind::kFnic || inj.kind == InjuryKind::kFfc
                             ? "LIMIT_CURVE"
                             : "INTERCEPTS";
      const Attribute* a = n.FindAttribute(attr);
      diag_.Error(a ? ix_.Loc(e, *a) : ix_.Loc(e), inj.element + " " + inj.name + ": " + x.what());
      ok = false;
    }
    if (ok) model_.injuries.push_back(std::move(inj));
  }
}

std::vector<Channel> Compiler::DistanceChannel(ElementIndex o) {
  const auto a = AttachedPoint(o, 1), b = AttachedPoint(o, 2);
  if (!a || !b) return {};
  Sensor sn;
  sn.kind = SensorKind::kBodyRel;
  sn.rel_signal = RelSignal::kDist;
  sn.frame1 = *a, sn.frame2 = *b;
  sn.component = 3;
  model_.probes.push_back(sn);
  Channel c{ChannelSource::kProbe,
            static_cast<int>(model_.probes.size()) - 1,
            3,
            0,
            {std::string(Trim(ix_.at(o).node->Value("NAME"))), "distance", "m", "NONE"}};
  SetFilter(o, c);
  return {c};
}

std::vector<std::pair<std::string, Channel>> Compiler::OutputChannels(ElementIndex o) {
  std::vector<std::pair<std::string, Channel>> out;
  auto add = [&](const std::string& family, Channel c) { out.emplace_back(family, std::move(c)); };
  OutputChannelsOf(o, add);
  for (size_t i = 0; i < out.size(); ++i) {
    Channel& c = out[i].second;
    SetFilter(o, c);
    c.resultant_of_previous = c.column.component == "R" && i >= 3 &&
                              out[i - 3].second.column.signal == c.column.signal &&
                              out[i - 3].second.column.component == "X";
  }
  return out;
}

void Compiler::SetFilter(ElementIndex o, Channel& c) {
  const std::string filter = Choice(ix_, o, "FILTER");
  c.cfc = model_.filter_ignore || filter.empty() ? 0 : CfcClassOf(filter);
  if (c.cfc <= 0) {
    c.cfc = 0;
    return;
  }
  c.column.filter = filter;
  c.extended = extended_all_ || Choice(ix_, o, "EXTENDED_SAMPLING") == "ON";
  if (!c.extended && !FilterFits(c.cfc, OutputStep())) {
    c.extended = true;
    if (warned_extended_.insert(c.cfc).second) {
      diag_.Warning(ix_.Loc(o, *ix_.at(o).node->FindAttribute("FILTER")),
                    "FILTER=\"" + filter + "\" cannot be applied at the output time step " +
                        FormatRoundTrip(OutputStep()) +
                        " s (its design frequency is above the Nyquist "
                        "frequency); outputs with this filter are sampled and filtered at the "
                        "integration step "
                        "(as with EXTENDED_SAMPLING) and written at the output step");
    }
  }
}

bool Compiler::FilterFits(int cfc, double dt) {
  try {
    CfcCoefficients(cfc, dt);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

// One probe of `sn` per component written (X Y Z R of a vector signal, else R), each a
// channel of `family` named after the output element `o`.
void Compiler::AddProbes(ElementIndex o, const std::string& name, Sensor sn,
                         const std::string& family, const char* unit, bool vector,
                         const AddChannel& add) {
  static const char* kComp[4] = {"X", "Y", "Z", "R"};
  for (int k = vector ? 0 : 3; k < 4; ++k) {
    sn.component = k;
    model_.probes.push_back(sn);
    add(family, {ChannelSource::kProbe,
                 static_cast<int>(model_.probes.size()) - 1,
                 k,
                 0,
                 {name, vector ? kComp[k] : "", unit, "NONE"},
                 0,
                 false,
                 false,
                 ix_.Path(o)});
  }
}

// OUTPUT_BODY: a body's (or a frame's) position, velocity or acceleration, in the axes
// CRDSYS names.
void Compiler::BodyOutputChannels(ElementIndex o, const std::string& name, const AddChannel& add) {
  const Node& n = *ix_.at(o).node;
  auto probe = [&](Sensor sn, const std::string& family, const char* unit, bool vector) {
    AddProbes(o, name, std::move(sn), family, unit, vector, add);
  };
  Sensor sn;
  sn.kind = SensorKind::kBody;
  const auto f1 = AttachedCrdsys(o, "CRDSYS_OBJECT_1.MB", "");
  if (!f1) return;
  sn.frame1 = *f1;
  sn.initial_position_W = InitialPose(sn.frame1).second;
  const std::string axes = Choice(ix_, o, "CRDSYS");
  sn.axes = axes == "OBJECT_1" ? 1 : axes == "OBJECT_2" ? 2 : 0;
  if (sn.axes == 2) {
    const auto f2 = AttachedCrdsys(o, "CRDSYS_OBJECT_2.MB", "CRDSYS_OBJECT_2.REF");
    if (!f2) {
      diag_.Error(ix_.Loc(o),
                  ix_.Describe(o) + ": CRDSYS=\"OBJECT_2\" needs a CRDSYS_OBJECT_2 child");
      return;
    }
    sn.frame2 = *f2;
  }
  static const std::map<std::string_view, std::tuple<BodySignal, const char*, const char*>>
      kSignals = {{"LIN_POS", {BodySignal::kLinPos, "lps", "m"}},
                  {"LIN_DISP", {BodySignal::kLinDisp, "lds", "m"}},
                  {"LIN_VEL", {BodySignal::kLinVel, "lvl", "m/s"}},
                  {"LIN_ACC", {BodySignal::kLinAcc, "lac", "m/s^2"}},
                  {"ANG_POS", {BodySignal::kAngPos, "aps", "rad"}},
                  {"ANG_VEL", {BodySignal::kAngVel, "avl", "rad/s"}},
                  {"ANG_ACC", {BodySignal::kAngAcc, "aac", "rad/s^2"}}};
  const auto it = kSignals.find(Choice(ix_, o, "SIGNAL_TYPE"));
  if (it == kSignals.end()) return;
  sn.body_signal = std::get<0>(it->second);
  if (Choice(ix_, o, "CORRECT_AX") == "ON") {
    if (sn.body_signal == BodySignal::kLinAcc)
      sn.correct_fields = true;
    else
      diag_.Warning(ix_.Loc(o, *n.FindAttribute("CORRECT_AX")),
                    "CORRECT_AX=\"ON\" applies to LIN_ACC only; ignored");
  }
  probe(sn, std::get<1>(it->second), std::get<2>(it->second), true);
}

// OUTPUT_CONTACT: the force and the penetration of each contact of CONTACT_LIST, or of
// their sum (SUM="ON"), in reference or body axes.
void Compiler::ContactOutputChannels(ElementIndex o, const std::string& name,
                                     const AddChannel& add) {
  const Node& n = *ix_.at(o).node;
  ContactProbe axes;
  if (Choice(ix_, o, "CRDSYS") == "BODY") {
    const ElementIndex body = Ref(ix_, o, "BODY", kRefBody);
    const auto it = body_index_.find(body);
    if (it == body_index_.end()) {
      diag_.Error(ix_.Loc(o), ix_.Describe(o) +
                                  ": CRDSYS=\"BODY\" needs the BODY whose axes the forces are in");
      return;
    }
    axes.axes_body = it->second;
  }
  const bool sum = Choice(ix_, o, "SUM") == "ON";
  static const char* kParts[5] = {"X", "Y", "Z", "R", "penetration"};
  auto columns = [&](const std::string& signal, const std::string& path) {
    const int index = static_cast<int>(model_.contact_probes.size());
    model_.contact_probes.push_back(axes);
    for (int part = 0; part < 5; ++part) {
      add("cntfrc", {ChannelSource::kContact,
                     index,
                     0,
                     part,
                     {signal, kParts[part], part == 4 ? "m" : "N", "NONE"},
                     0,
                     false,
                     false,
                     path});
    }
  };
  if (sum) columns(name, ix_.Path(o));
  const std::string list = ix_.SubstituteText(o, n.Value("CONTACT_LIST"), nullptr);
  for (std::string_view item : SplitWhitespace(list)) {
    const auto it = contact_index_.find(ix_.Resolve(o, item, kRefContact).element);
    if (it == contact_index_.end()) continue;
    if (!sum) {
      axes.contacts = {it->second};
      // In a body's axes the signal says so, so that it cannot be taken for the
      // reference-axes columns of the same contact.
      const std::string& path = model_.contacts[it->second].path;
      if (axes.axes_body < 0) {
        columns(LastName(path), path);
      } else {
        const std::string& body = model_.body_path[axes.axes_body];
        columns(LastName(path) + "@" + LastName(body), path + "@" + body);
      }
    } else {
      model_.contact_probes.back().contacts.push_back(it->second);
    }
  }
}

// OUTPUT_RESTRAINT: per component of the restraint, its deflection, rate, load and the
// parts of the load.
void Compiler::RestraintOutputChannels(ElementIndex o, const AddChannel& add) {
  const Node& n = *ix_.at(o).node;
  const bool extended = Choice(ix_, o, "EXTENDED") == "ON";
  const std::string list = ix_.SubstituteText(o, n.Value("RESTRAINT_LIST"), nullptr);
  for (std::string_view item : SplitWhitespace(list)) {
    const auto it = restraint_index_.find(ix_.Resolve(o, item, kRefRestraint).element);
    if (it == restraint_index_.end()) continue;
    const Restraint& r = model_.restraints[it->second];
    for (int k = 0; k < r.ncomponents; ++k) {
      const std::string dof =
          RestraintDofName(r, model_.restraint_components[r.first_component + k].dof);
      const bool rot = dof[0] == 'R' || r.kind == RestraintKind::kFlexTors;
      static const char* kParts[6] = {"deflection", "rate",    "load",
                                      "elastic",    "damping", "friction"};
      for (int part = 0; part < (extended ? 6 : 3); ++part) {
        const char* unit = part == 0   ? (rot ? "rad" : "m")
                           : part == 1 ? (rot ? "rad/s" : "m/s")
                                       : (rot ? "N*m" : "N");
        add(rot ? "rtt" : "rtf",
            {ChannelSource::kRestraint,
             it->second,
             static_cast<int>(k),
             part,
             {LastName(model_.restraint_path[it->second]), dof + " " + kParts[part], unit, "NONE"},
             0,
             false,
             false,
             model_.restraint_path[it->second]});
      }
    }
  }
}

void Compiler::OutputChannelsOf(ElementIndex o, const AddChannel& add) {
  const Node& n = *ix_.at(o).node;
  const std::string name = std::string(Trim(n.Value("NAME")));
  auto probe = [&](Sensor sn, const std::string& family, const char* unit, bool vector) {
    AddProbes(o, name, std::move(sn), family, unit, vector, add);
  };
  if (n.name == "OUTPUT_BODY") {
    BodyOutputChannels(o, name, add);
  } else if (n.name == "OUTPUT_BODY_REL") {
    Sensor sn;
    sn.kind = SensorKind::kBodyRel;
    const auto a = AttachedPoint(o, 1), b = AttachedPoint(o, 2);
    if (!a || !b) return;
    sn.frame1 = *a, sn.frame2 = *b;
    const std::string sig = Choice(ix_, o, "SIGNAL_TYPE");
    if (sig == "DIST")
      sn.rel_signal = RelSignal::kDist, probe(sn, "rds", "m", false);
    else if (sig == "DIST_VEL")
      sn.rel_signal = RelSignal::kDistVel, probe(sn, "dvl", "m/s", false);
    else if (sig == "REL_POS")
      sn.rel_signal = RelSignal::kRelPos, probe(sn, "rds", "m", true);
    else if (sig == "REL_VEL")
      sn.rel_signal = RelSignal::kRelVel, probe(sn, "dvl", "m/s", true);
    else
      diag_.Warning(ix_.Loc(o),
                    ix_.Describe(o) + ": SIGNAL_TYPE=\"" + std::string(sig) + "\" is not written");
  } else if (n.name == "OUTPUT_JOINT_CONSTRAINT") {
    const auto it = joint_index_.find(Ref(ix_, o, "JOINT", kRefJoint));
    if (it == joint_index_.end()) return;
    Sensor sn;
    sn.kind = SensorKind::kJointConstraint;
    sn.joint = it->second;
    sn.torque = Choice(ix_, o, "SIGNAL_TYPE") == "TORQUE";
    sn.child_side = true;
    probe(sn, sn.torque ? "trq" : "frc", sn.torque ? "N*m" : "N", true);
  } else if (n.name == "OUTPUT_JOINT_DOF") {
    const std::string sig = Choice(ix_, o, "SIGNAL_TYPE");
    const int sub = sig == "VEL" ? 1 : sig == "ACC" ? 2 : 0;
    const char* family = sub == 0 ? "jps" : sub == 1 ? "jvl" : "jac";
    const std::string list = ix_.SubstituteText(o, n.Value("JOINT_LIST"), nullptr);
    std::vector<JointIndex> joints;
    for (std::string_view item : SplitWhitespace(list)) {
      if (item == "ALL") {
        for (JointIndex j = 0; j < model_.njoint(); ++j) joints.push_back(j);
      } else if (const auto it = joint_index_.find(ix_.Resolve(o, item, kRefJoint).element);
                 it != joint_index_.end()) {
        joints.push_back(it->second);
      }
    }
    for (JointIndex j : joints) {
      const std::vector<std::string>& dofs = JointDofNames(model_.joint_type[j]);
      for (size_t k = 0; k < dofs.size(); ++k) {
        const bool rot = dofs[k][0] == 'R';
        const char* unit = sub == 0   ? (rot ? "rad" : "m")
                           : sub == 1 ? (rot ? "rad/s" : "m/s")
                                      : (rot ? "rad/s^2" : "m/s^2");
        add(family, {ChannelSource::kJointDof,
                     j,
                     static_cast<int>(k),
                     sub,
                     {LastName(model_.joint_path[j]), dofs[k], unit, "NONE"},
                     0,
                     false,
                     false,
                     model_.joint_path[j]});
      }
    }
  } else if (n.name == "OUTPUT_RESTRAINT") {
    RestraintOutputChannels(o, add);
  } else if (n.name == "OUTPUT_SENSOR") {
    const auto it = sensor_index_.find(Ref(ix_, o, "SENSOR", kRefSensor));
    if (it == sensor_index_.end()) return;
    add("sns",
        {ChannelSource::kSensor,
         it->second,
         0,
         0,
         {name, model_.sensors[it->second].name, SensorUnit(model_.sensors[it->second]), "NONE"},
         0,
         false,
         false,
         ix_.Path(o)});
  } else if (n.name == "OUTPUT_SWITCH") {
    const std::string list = ix_.SubstituteText(o, n.Value("SWITCH_LIST"), nullptr);
    for (std::string_view item : SplitWhitespace(list)) {
      const auto it = switch_index_.find(ix_.Resolve(o, item, kRefSwitch).element);
      if (it == switch_index_.end()) continue;
      add("swi", {ChannelSource::kSwitch,
                  it->second,
                  0,
                  0,
                  {name, model_.switches[it->second].name, "-", "NONE"},
                  0,
                  false,
                  false,
                  ix_.Path(o)});
    }
  } else if (n.name == "OUTPUT_CONTACT") {
    ContactOutputChannels(o, name, add);
  }
}

std::string Compiler::RestraintDofName(const Restraint& r, int dof) const {
  static const char* kSix[6] = {"D1", "D2", "D3", "R1", "R2", "R3"};
  switch (r.kind) {
    case RestraintKind::kCardan:
      return kSix[3 + dof];
    case RestraintKind::kJoint:
      return JointDofNames(model_.joint_type[r.joint])[dof];
    case RestraintKind::kSixDof:
    case RestraintKind::kPoint:
      return kSix[dof];
    case RestraintKind::kFlexTors:
      return dof == 0 ? "bending" : "torsion";
    case RestraintKind::kKelvin:
      return "elongation";
  }
  return "";
}

const char* Compiler::SensorUnit(const Sensor& sn) {
  if (sn.kind == SensorKind::kJointConstraint) return sn.torque ? "N*m" : "N";
  if (sn.kind == SensorKind::kBodyRel)
    return sn.rel_signal == RelSignal::kDist || sn.rel_signal == RelSignal::kRelPos ? "m" : "m/s";
  switch (sn.body_signal) {
    case BodySignal::kLinPos:
    case BodySignal::kLinDisp:
      return "m";
    case BodySignal::kLinVel:
      return "m/s";
    case BodySignal::kLinAcc:
      return "m/s^2";
    case BodySignal::kAngPos:
      return "rad";
    case BodySignal::kAngVel:
      return "rad/s";
    case BodySignal::kAngAcc:
      return "rad/s^2";
  }
  return "";
}

std::string Compiler::Stem(const std::string& path) {
  std::string s = path.substr(path.find_last_of('/') + 1);
  if (const size_t dot = s.rfind('.'); dot != std::string::npos && dot > 0) s.resize(dot);
  return s.empty() ? "run" : s;
}

}  // namespace manikin::sim::compile_detail
